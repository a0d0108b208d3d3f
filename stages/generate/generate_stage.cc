#include "stages/generate/generate_stage.h"

#include "pipeline/engine/memory_estimate.h"
#include "stages/generate/generate_options.h"

namespace comand::stage::generate {
namespace {

Json Params(const Config& c) {
  return ::comand::generate::ReadGenerateOptions(c.Section("generate"))
      .ToJson();
}

// The store and the latents (the matching database) read whole, both
// models, and the cache it writes (at most the store's joints again).
int64_t Memory(const RunContext& ctx) {
  auto bytes = [&](const char* stage, const char* file) {
    return memory::FileBytes((ctx.InputDir(stage) / file).string());
  };
  const int64_t frames =
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
  return 2 * memory::StoreBytes(frames) +
         3 * (bytes("l2m", "model.pt") + bytes("t2l", "model.pt")) +
         2 * bytes("latents", "latents.h5");
}

}  // namespace

StageSpec Spec() {
  return {"generate",
          {"ingest", "latents", "l2m", "t2l"},
          Params,
          Memory,
          nullptr,
          ::comand::generate::GenerateOptionDocs};
}

}  // namespace comand::stage::generate
