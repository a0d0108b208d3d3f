#include "stages/t2l/t2l_stage.h"

#include "pipeline/core/text/word_vectors.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/t2l/t2l_options.h"

namespace comand::stage::t2l {
namespace {

// Tokens of a caption plus its latents: the longest sequence T2L sees.
constexpr int64_t kMaxSequence = 64;

Json Params(const Config& c) {
  return stages::ReadT2lOptions(c.Section("t2l")).ToJson();
}

// The store, the word-vector table (read whole, twice at most while it
// loads) and the training of two encoders and a decoder.
int64_t Memory(const RunContext& ctx) {
  const stages::T2lOptions o =
      stages::ReadT2lOptions(ctx.config->Section("t2l"));
  const bool table = o.text_features == "word_vectors";
  const int64_t fixed =
      memory::StoreBytes(memory::StoreFrames(
          (ctx.InputDir("ingest") / "motions.h5").string())) +
      (table ? 2 * memory::FileBytes(text::DefaultWordVectorsPath()) : 0);
  return fixed + memory::DualTransformerTrainingBytes(o.num_layers,
                                                      o.model_dim,
                                                      o.ff_dim,
                                                      o.num_heads,
                                                      o.batch_size,
                                                      kMaxSequence);
}

bool Checkpoints(const Config&) { return true; }

}  // namespace

StageSpec Spec() {
  return {"t2l",
          {"ingest", "latents"},
          Params,
          Memory,
          Checkpoints,
          stages::T2lOptionDocs};
}

}  // namespace comand::stage::t2l
