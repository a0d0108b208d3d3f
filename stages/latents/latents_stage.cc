#include "stages/latents/latents_stage.h"

#include "pipeline/engine/memory_estimate.h"
#include "stages/pae/pae_options.h"

namespace comand::stage::latents {
namespace {

// The PAE's options decide the latents too.
Json Params(const Config& c) {
  return stages::ReadPaeOptions(c.Section("pae")).ToJson();
}

// The store plus encoder passes of 256 windows.
int64_t Memory(const RunContext& ctx) {
  const int64_t window =
      stages::ReadPaeOptions(ctx.config->Section("pae")).window_length;
  const int64_t frames =
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
  return frames == 0 ? 0 : memory::PaeBytes(frames, 256, window);
}

}  // namespace

StageSpec Spec() {
  return {"latents",
          {"ingest", "windows", "pae"},
          Params,
          Memory,
          nullptr,
          NoOptionDocs};
}

}  // namespace comand::stage::latents
