// The exported table of the torch plugin (pipeline/torch_plugin_api.h).

#include <ATen/Parallel.h>
#include <torch/cuda.h>
#include <torch/version.h>

#include "pipeline/core/error.h"
#include "pipeline/torch_plugin_api.h"
#include "stages/torch/pae_stage.h"
#include "stages/torch/torch_runtime.h"

namespace comand {
namespace {

const char* LibtorchVersion() { return TORCH_VERSION; }

std::string Configure(int threads, const std::string& device) {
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
    if (name == "pae") return torch_stages::RunPaeStage(context);
    if (name == "latents") return torch_stages::RunLatentsStage(context);
  } catch (const c10::Error& e) {
    // A libtorch error inside a stage: report it as an input problem of the
    // stage (shapes and files come from the run), without the C++ backtrace.
    throw InputError(context.stage_dir.string(),
                     name,
                     std::string("libtorch: ") + e.what_without_backtrace());
  }
  throw NotAvailableError("the torch plugin has no stage '" + name + "'");
}

const TorchPluginApi kApi = {kTorchPluginAbiVersion,
                             &LibtorchVersion,
                             &Configure,
                             &NumThreads,
                             &CudaAvailable,
                             &RunStage};

}  // namespace
}  // namespace comand

extern "C" __attribute__((visibility("default"))) const comand::TorchPluginApi*
comand_torch_plugin_api() {
  return &comand::kApi;
}
