#include "stages/nn/torch_runtime.h"

#include <thread>

#include <ATen/Parallel.h>
#include <omp.h>
#include <torch/cuda.h>

#include "pipeline/core/error.h"

namespace comand::torch_stages {

void SetTorchThreads(int threads) {
  const int n =
      threads > 0
          ? threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  at::set_num_threads(n);
  omp_set_num_threads(n);
}

torch::Device ParseDevice(const std::string& source,
                          const std::string& device) {
  if (device == "cpu") return torch::Device(torch::kCPU);
  if (device.rfind("cuda", 0) == 0) {
    if (!torch::cuda::is_available()) {
      throw InputError(
          source,
          "device",
          "'" + device +
              "' requested but this libtorch has no usable CUDA device");
    }
    try {
      return torch::Device(device);
    } catch (const c10::Error&) {
      throw InputError(
          source,
          "device",
          "cannot parse '" + device + "' (expected cpu, cuda or cuda:N)");
    }
  }
  throw InputError(
      source, "device", "expected cpu, cuda or cuda:N, got '" + device + "'");
}

}  // namespace comand::torch_stages
