// The exported table of the torch plugin (pipeline/torch_plugin_api.h).

#include <ATen/Parallel.h>
#include <torch/cuda.h>
#include <torch/version.h>

#include "pipeline/core/error.h"
#include "pipeline/torch_plugin_api.h"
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

const TorchPluginApi kApi = {kTorchPluginAbiVersion,
                             &LibtorchVersion,
                             &Configure,
                             &NumThreads,
                             &CudaAvailable};

}  // namespace
}  // namespace comand

extern "C" __attribute__((visibility("default"))) const comand::TorchPluginApi*
comand_torch_plugin_api() {
  return &comand::kApi;
}
