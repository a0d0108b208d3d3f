#pragma once
// libtorch process settings shared by every torch stage: thread count and
// device selection from the config's top-level `threads` and `device`.

#include <string>

#include <torch/types.h>

namespace comand::torch_stages {

// Sets at::set_num_threads (0 = all cores) once per call. Debian's libtorch
// starts with one intra-op thread, so 0 must be resolved explicitly.
void SetTorchThreads(int threads);

// Parses "cpu", "cuda" or "cuda:N" into a torch::Device. Throws InputError
// naming `source` when the string is malformed or CUDA is not available.
torch::Device ParseDevice(const std::string& source, const std::string& device);

}  // namespace comand::torch_stages
