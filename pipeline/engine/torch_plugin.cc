// The exported table of the torch plugin (pipeline/engine/torch_plugin_api.h).

#include "torch_plugin_abi.h"  // generated: COMAND_TORCH_PLUGIN_ABI
#include <ATen/Parallel.h>
#include <torch/cuda.h>
#include <torch/version.h>

#include "eval/torch/evaluator_model.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage_table.h"
#include "pipeline/engine/torch_plugin_api.h"
#include "stages/generate/torch/synthesis.h"
#include "stages/nn/torch_runtime.h"

namespace comand {
namespace {

const char* LibtorchVersion() { return TORCH_VERSION; }

std::string Configure(int threads,
                      const std::string& device,
                      Verbosity verbosity) {
  SetVerbosity(verbosity);
  try {
    torch_stages::SetTorchThreads(threads);
    torch_stages::ParseDevice("config", device);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

int NumThreads() { return at::get_num_threads(); }
bool CudaAvailable() { return torch::cuda::is_available(); }

StageReport RunStage(const std::string& name, const RunContext& context) {
  try {
    for (const TorchStageEntry& entry : TorchStageEntries()) {
      if (name == entry.name) return entry.run(context);
    }
  } catch (const c10::Error& e) {
    // A libtorch error inside a stage: report it as an input problem of the
    // stage (shapes and files come from the run), without the C++ backtrace.
    throw InputError(context.stage_dir.string(),
                     name,
                     std::string("libtorch: ") + e.what_without_backtrace());
  }
  throw NotAvailableError("the torch plugin has no stage '" + name + "'");
}

void Embed(const EmbedRequest& request) {
  torch_stages::SetTorchThreads(request.threads);
  eval_torch::EmbedFiles files;
  files.weights = request.weights;
  files.motions = request.motions;
  files.m_lens = request.m_lens;
  files.motion_out = request.motion_out;
  files.words = request.words;
  files.pos = request.pos;
  files.cap_lens = request.cap_lens;
  files.text_out = request.text_out;
  files.batch_size = request.batch_size;
  files.device = request.device;
  try {
    eval_torch::RunEmbed(files);
  } catch (const c10::Error& e) {
    throw InputError(request.weights,
                     "",
                     std::string("libtorch: ") + e.what_without_backtrace());
  }
}

RowMatrixXf Synthesize(const SynthesisRequest& request) {
  torch_stages::SetTorchThreads(request.threads);
  try {
    return torch_stages::Synthesize(request);
  } catch (const c10::Error& e) {
    throw InputError(request.run_dir,
                     "",
                     std::string("libtorch: ") + e.what_without_backtrace());
  }
}

const TorchPluginApi kApi = {COMAND_TORCH_PLUGIN_ABI,
                             &LibtorchVersion,
                             &Configure,
                             &NumThreads,
                             &CudaAvailable,
                             &RunStage,
                             &Embed,
                             &Synthesize};

}  // namespace
}  // namespace comand

extern "C" __attribute__((visibility("default"))) const comand::TorchPluginApi*
comand_torch_plugin_api() {
  return &comand::kApi;
}
