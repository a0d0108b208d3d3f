#pragma once
// A torch stage as the binary sees it: name, parameters and code version
// come from torch-free option structs, so status checks and config
// validation never load libtorch; Run() opens the plugin
// (pipeline/engine/torch_loader.h) and runs the stage there.

#include <memory>
#include <string>

#include "pipeline/engine/stage.h"

namespace comand {

// `params` are the stage's resolved options; the thread count and device are
// added to them, because libtorch results are reproducible only at a fixed
// thread count (architecture.md §4).
std::unique_ptr<Stage> MakeTorchStage(const std::string& name,
                                      Json params,
                                      std::string code_version,
                                      bool uses_checkpoints,
                                      const Config& config);

}  // namespace comand
