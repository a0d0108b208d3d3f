#pragma once
// Opens the libtorch plugin on demand (pipeline/engine/torch_plugin_api.h).
//
// The plugin is looked up at $COMAND_TORCH_PLUGIN, else as
// libcomand_torch.so beside the running executable. It is opened once per
// process; commands that never call this never load libtorch.

#include "pipeline/engine/torch_plugin_api.h"

namespace comand {

// Loads the plugin (once) and returns its table. Throws NotAvailableError
// when the plugin is missing (a build with COMAND_WITH_TORCH=OFF) or does
// not match this binary's ABI version.
const TorchPluginApi& LoadTorchPlugin();

// Whether libtorch is mapped into this process (for tests of the lazy load).
bool TorchLoaded();

}  // namespace comand
