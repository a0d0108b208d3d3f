// `comand embed` (architecture.md §2): evaluator embeddings from given .npy
// inputs. The evaluator runs in the libtorch plugin
// (pipeline/engine/torch_loader.h), eval/torch/evaluator_model.h RunEmbed. The
// plugin writes the motion embeddings before it reads the text inputs, so it
// writes both outputs to temporary names that are renamed into place only when
// both succeeded: an error writes nothing.

#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/torch_loader.h"

namespace comand {
namespace {

// Runs `api.embed` on `r` with its outputs staged under temporary names.
void EmbedAtomically(const TorchPluginApi& api, const EmbedRequest& r) {
  EmbedRequest staged = r;
  staged.motion_out = TempPathFor(r.motion_out);
  if (!r.text_out.empty()) staged.text_out = TempPathFor(r.text_out);
  const auto discard = [&staged] {
    std::remove(staged.motion_out.c_str());
    if (!staged.text_out.empty()) std::remove(staged.text_out.c_str());
  };
  try {
    api.embed(staged);
  } catch (const InputError& e) {
    discard();
    // Errors about an output name the path the user gave.
    if (e.source() == staged.motion_out)
      throw InputError(r.motion_out, e.field(), e.problem());
    if (!r.text_out.empty() && e.source() == staged.text_out)
      throw InputError(r.text_out, e.field(), e.problem());
    throw;
  } catch (...) {
    discard();
    throw;
  }
  try {
    CommitFile(staged.motion_out, r.motion_out);
    if (!r.text_out.empty()) CommitFile(staged.text_out, r.text_out);
  } catch (...) {
    discard();
    throw;
  }
}

}  // namespace

void AddEmbedCommand(CLI::App* app) {
  auto r = std::make_shared<EmbedRequest>();
  CLI::App* sub =
      app->add_subcommand("embed", "Evaluator embeddings from given inputs");
  sub->add_option("--weights",
                  r->weights,
                  "Evaluator weights file (tools/convert_evaluator.py or the "
                  "evaluator stage's weights.h5)")
      ->required();
  sub->add_option("--motions",
                  r->motions,
                  "Normalised motions (B, T, 263) .npy, zero after m_len")
      ->required();
  sub->add_option("--m-lens", r->m_lens, "Motion lengths (B,) int32/int64 .npy")
      ->required();
  sub->add_option("--motion-out",
                  r->motion_out,
                  "Output: motion embeddings (B, E) float32 .npy")
      ->required();
  sub->add_option("--words", r->words, "Word vectors (B, L, dim_word) .npy");
  sub->add_option("--pos", r->pos, "POS one-hots (B, L, 15) .npy");
  sub->add_option("--cap-lens",
                  r->cap_lens,
                  "Caption lengths incl. sos/eos (B,) int32/int64 .npy");
  sub->add_option(
      "--text-out", r->text_out, "Output: text embeddings (B, E) float32 .npy");
  sub->add_option("--batch-size", r->batch_size, "Rows per forward pass")
      ->check(CLI::PositiveNumber);
  sub->add_option(
         "--threads", r->threads, "libtorch intra-op threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--device", r->device, "cpu, cuda or cuda:N");
  sub->callback([r] {
    const TorchPluginApi& api = LoadTorchPlugin();
    const std::string problem =
        api.configure(r->threads, r->device, GetVerbosity());
    if (!problem.empty()) throw InputError("--device", "", problem);
    EmbedAtomically(api, *r);
  });
}

}  // namespace comand
