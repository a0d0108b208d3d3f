#include "stages/evaluator/evaluator_stage.h"

#include "pipeline/engine/memory_estimate.h"
#include "stages/evaluator/evaluator_options.h"

namespace comand::stage::evaluator {
namespace {

eval_torch::EvaluatorOptions OptionsOf(const Config& c) {
  return eval_torch::ReadEvaluatorOptions(c.Section("evaluator"));
}

Json Params(const Config& c) { return OptionsOf(c).ToJson(); }

// Given weights: the file, read and converted once. Training: the store,
// the weights of the three networks with their gradients and Adam moments
// (GRUs of 3 gates over [input, hidden], the movement convolutions) and the
// activations of a batch of padded motions.
int64_t Memory(const RunContext& ctx) {
  const eval_torch::EvaluatorOptions o = OptionsOf(*ctx.config);
  if (!o.weights.empty()) return 3 * memory::FileBytes(o.weights);
  const int64_t parameters =
      6 * o.text_hidden * (o.text_hidden + 300) +
      6 * o.motion_hidden * (o.motion_hidden + o.movement_hidden) +
      8 * o.movement_hidden * (memory::kFeatureDims + o.movement_hidden);
  const int64_t frames =
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
  return memory::StoreBytes(frames) + 16 * parameters +
         8 * o.batch_size * memory::kMaxEvalRows * memory::kFeatureDims *
             memory::kFloatBytes;
}

// Only training keeps checkpoints.
bool Checkpoints(const Config& c) { return OptionsOf(c).weights.empty(); }

}  // namespace

StageSpec Spec() {
  return {"evaluator",
          {"ingest"},
          Params,
          Memory,
          Checkpoints,
          eval_torch::EvaluatorOptionDocs};
}

}  // namespace comand::stage::evaluator
