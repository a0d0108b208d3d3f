// `comand torch-info`: opens the libtorch plugin and reports what it sees.
// It is the one subcommand besides the torch stages that loads libtorch.

#include <iostream>

#include <CLI/CLI.hpp>

#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/torch_loader.h"

namespace comand {

void AddTorchInfoCommand(CLI::App* app) {
  auto threads = std::make_shared<int>(0);
  auto device = std::make_shared<std::string>("cpu");
  CLI::App* sub = app->add_subcommand(
      "torch-info",
      "Load the libtorch plugin and print version, threads, devices");
  sub->add_option(
         "--threads", *threads, "Intra-op threads to set (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--device", *device, "Device to check: cpu, cuda, cuda:N");
  sub->callback([threads, device] {
    const TorchPluginApi& api = LoadTorchPlugin();
    const std::string problem =
        api.configure(*threads, *device, GetVerbosity());
    if (!problem.empty()) throw InputError("--device", "", problem);
    std::cout << "libtorch " << api.libtorch_version() << "\n"
              << "threads " << api.num_threads() << "\n"
              << "cuda "
              << (api.cuda_available() ? "available" : "not available") << "\n"
              << "device " << *device << "\n";
  });
}

}  // namespace comand
