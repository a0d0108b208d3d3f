#pragma once
// The interface between the `comand` binary and its libtorch plugin
// (libcomand_torch.so, built from every stage's torch/ target and eval/torch).
//
// Linking libtorch costs ~0.45 s and ~160 MB at process start, so the binary
// does not link it: commands that need torch open the plugin on demand
// (pipeline/engine/torch_loader.h). The plugin exports one C symbol,
// `comand_torch_plugin_api`, returning a pointer to this table. Both sides
// are built from the same tree with the same compiler, so C++ types may cross.

#include <cstdint>
#include <string>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage.h"

namespace comand {

// The inputs of `comand embed` (architecture.md §2): .npy paths; the four
// text paths are all empty or all set.
struct EmbedRequest {
  std::string weights, motions, m_lens, motion_out;
  std::string words, pos, cap_lens, text_out;
  int64_t batch_size = 256;  // rows per forward pass
  int threads = 0;           // libtorch intra-op threads (0 = all cores)
  std::string device = "cpu";
};

// The inputs of `comand generate` and `comand compose` (architecture.md §2):
// exactly one of `text` (with `seconds`) and `timeline` is set.
struct SynthesisRequest {
  std::string run_dir;   // a `comand run` work directory
  std::string text;      // generate: the caption
  double seconds = 0;    // generate: J = round half up, ≥ 1
  std::string timeline;  // compose: the SPEC (stages/matching/timeline.h)
  bool match = false;    // nearest-neighbour matching of the T2L latents
  uint64_t seed = 0;     // compose: the cluster member draws
  int threads = 0;       // libtorch intra-op threads (0 = all cores)
  std::string device = "cpu";
};

struct TorchPluginApi {
  // The plugin's build stamp, COMAND_TORCH_PLUGIN_ABI (generated
  // torch_plugin_abi.h: a digest of the headers whose types cross this
  // boundary); the loader refuses a plugin whose stamp is not its own.
  const char* abi_stamp;
  // libtorch's version string, e.g. "1.13.1".
  const char* (*libtorch_version)();
  // Sets libtorch's intra-op threads (0 = all cores: Debian's libtorch starts
  // with one), the plugin's log verbosity (its copy of comand_core has its
  // own: `comand -q` must silence the torch stages too) and checks that
  // `device` ("cpu" or "cuda[:N]") is usable. Returns an empty string on
  // success, else the problem.
  std::string (*configure)(int threads,
                           const std::string& device,
                           Verbosity verbosity);
  // libtorch's current intra-op thread count.
  int (*num_threads)();
  // Whether CUDA is usable in this libtorch build.
  bool (*cuda_available)();
  // Runs the torch stage `name` ("pae", "latents", ...) in `context`, after
  // configure(), through the generated TorchStageEntries()
  // (pipeline/engine/stage_table.h); its options come from context.config.
  // Throws InputError, or NotAvailableError for a name the plugin does not
  // have.
  StageReport (*run_stage)(const std::string& name, const RunContext& context);
  // `comand embed`: runs the evaluator of request.weights on the .npy
  // inputs and writes the embeddings (eval/torch/evaluator_model.h). Throws
  // InputError naming the file and the problem.
  void (*embed)(const EmbedRequest& request);
  // `comand generate` / `comand compose`: the joint positions [20·J, 66] of
  // the request (stages/generate/torch/synthesis.h Synthesize). Throws
  // InputError naming the file or option and the problem.
  RowMatrixXf (*synthesize)(const SynthesisRequest& request);
};

}  // namespace comand

extern "C" {
// The plugin's entry point.
const comand::TorchPluginApi* comand_torch_plugin_api();
}
