#include "stages/evaluate/evaluate_stage.h"

#include <algorithm>

#include "pipeline/core/hdf5_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/evaluate/evaluate_options.h"

namespace comand::stage::evaluate {
namespace {

// Upper bound on the evaluation's test items: the captions of the test
// motions (each item carries at least one caption), from two small i32
// datasets of the store instead of the whole store.
int64_t TestCaptions(const std::string& motions_h5) {
  try {
    const Hdf5Reader r(motions_h5);
    const std::vector<int32_t> split = r.ReadI32("/motions/split");
    const std::vector<int32_t> motion = r.ReadI32("/captions/motion");
    return std::count_if(motion.begin(), motion.end(), [&](int32_t m) {
      return m >= 0 && m < static_cast<int32_t>(split.size()) && split[m] == 2;
    });
  } catch (const InputError&) {
    return 0;
  }
}

Json Params(const Config& c) {
  return ::comand::evaluate::ReadEvaluateOptions(c.Section("evaluate"))
      .ToJson();
}

// The store, the IK cache and the evaluator's weights, a batch of padded
// evaluator inputs and the embeddings of every test draw.
int64_t Memory(const RunContext& ctx) {
  const ::comand::evaluate::EvaluateOptions o =
      ::comand::evaluate::ReadEvaluateOptions(ctx.config->Section("evaluate"));
  const std::string store = (ctx.InputDir("ingest") / "motions.h5").string();
  const int64_t frames = memory::StoreFrames(store);
  if (frames == 0) return 0;
  const int64_t files =
      memory::FileBytes((ctx.InputDir("ik") / "cache.h5").string()) +
      memory::FileBytes((ctx.InputDir("evaluator") / "weights.h5").string());
  return memory::EvaluateBytes(
      frames, files, TestCaptions(store) * o.crops_per_item, o.batch_size);
}

}  // namespace

StageSpec Spec() {
  return {
      "evaluate",
      {"ingest", "windows", "latents", "clusters", "l2m", "ik", "evaluator"},
      Params,
      Memory,
      nullptr,
      ::comand::evaluate::EvaluateOptionDocs};
}

}  // namespace comand::stage::evaluate
