#pragma once
// Options of the windows stage (config section `windows`, architecture.md
// §1). The window length is the PAE's (`pae.window_length`), read with the
// PAE options: a parameter of both stages.

#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::stages {

struct WindowsOptions {
  int train_stride = 1;    // frames between training-window centres (5 on CPU)
  int window_length = 41;  // pae.window_length: Tw, odd (2 s at 20 fps + 1)
  // Throws InputError naming the config line and `windows.<key>`.
  void Check(const ConfigNode& windows) const;
  // The resolved options that determine the windows (the stage's params).
  Json ToJson() const;
};
// Reads the `windows` section and pae.window_length, and checks them.
WindowsOptions ReadWindowsOptions(const Config& config);
// The fields of the `windows` section (window_length is pae's, not a key).
const OptionList<WindowsOptions>& WindowsOptionFields();
std::vector<OptionDoc> WindowsOptionDocs();

}  // namespace comand::stages
