#include "stages/pae/pae_stage.h"

#include <algorithm>

#include "pipeline/engine/memory_estimate.h"
#include "stages/pae/pae_options.h"

namespace comand::stage::pae {
namespace {

Json Params(const Config& c) {
  return stages::ReadPaeOptions(c.Section("pae")).ToJson();
}

// The store plus training batches (at least 256 windows: the validation
// passes).
int64_t Memory(const RunContext& ctx) {
  const stages::PaeOptions o =
      stages::ReadPaeOptions(ctx.config->Section("pae"));
  const int64_t frames =
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
  if (frames == 0) return 0;  // unreadable: the stage reports it
  return memory::PaeBytes(
      frames, std::max<int64_t>(o.batch_size, 256), o.window_length);
}

bool Checkpoints(const Config&) { return true; }

}  // namespace

StageSpec Spec() {
  return {"pae",
          {"ingest", "windows"},
          Params,
          Memory,
          Checkpoints,
          stages::PaeOptionDocs};
}

}  // namespace comand::stage::pae
