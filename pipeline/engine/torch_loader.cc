#include "pipeline/engine/torch_loader.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>

#include "torch_plugin_abi.h"  // generated: COMAND_TORCH_PLUGIN_ABI
#include <dlfcn.h>
#include <unistd.h>

#include "pipeline/core/error.h"

namespace comand {
namespace fs = std::filesystem;

namespace {

fs::path PluginPath() {
  if (const char* env = std::getenv("COMAND_TORCH_PLUGIN")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::current_path() : exe.parent_path()) / "libcomand_torch.so";
}

}  // namespace

const TorchPluginApi& LoadTorchPlugin() {
  static std::once_flag once;
  static const TorchPluginApi* api = nullptr;
  static std::string error;
  std::call_once(once, [] {
    const fs::path path = PluginPath();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      error = path.string() + ": cannot load the libtorch plugin (" +
              dlerror() +
              "); rebuild with COMAND_WITH_TORCH=ON or set COMAND_TORCH_PLUGIN";
      return;
    }
    using Entry = const TorchPluginApi* (*)();
    auto entry =
        reinterpret_cast<Entry>(dlsym(handle, "comand_torch_plugin_api"));
    if (entry == nullptr) {
      error = path.string() +
              ": not a comand torch plugin (no comand_torch_plugin_api)";
      return;
    }
    const TorchPluginApi* table = entry();
    if (std::string(table->abi_stamp) != COMAND_TORCH_PLUGIN_ABI) {
      error = path.string() + ": plugin ABI stamp " + table->abi_stamp +
              ", binary expects " + COMAND_TORCH_PLUGIN_ABI +
              " (a stale build: rebuild both)";
      return;
    }
    api = table;
  });
  if (api == nullptr) throw NotAvailableError(error);
  return *api;
}

bool TorchLoaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libtorch") != std::string::npos &&
        line.find("libcomand_torch") == std::string::npos)
      return true;
  }
  return false;
}

}  // namespace comand
