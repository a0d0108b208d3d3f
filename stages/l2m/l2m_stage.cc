#include "stages/l2m/l2m_stage.h"

#include "pipeline/engine/memory_estimate.h"
#include "stages/l2m/l2m_options.h"

namespace comand::stage::l2m {
namespace {

Json Params(const Config& c) {
  return stages::ReadL2mOptions(c.Section("l2m")).ToJson();
}

// The store and the training of two encoders and a decoder (3 stacks of
// num_layers) over clips of max_frames frames.
int64_t Memory(const RunContext& ctx) {
  const stages::L2mOptions o =
      stages::ReadL2mOptions(ctx.config->Section("l2m"));
  const int64_t store = memory::StoreBytes(
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string()));
  return store + memory::DualTransformerTrainingBytes(o.num_layers,
                                                      o.model_dim,
                                                      o.ff_dim,
                                                      o.num_heads,
                                                      o.batch_size,
                                                      o.max_frames);
}

bool Checkpoints(const Config&) { return true; }

}  // namespace

StageSpec Spec() {
  return {"l2m",
          {"ingest", "latents"},
          Params,
          Memory,
          Checkpoints,
          stages::L2mOptionDocs};
}

}  // namespace comand::stage::l2m
