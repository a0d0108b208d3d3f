#include "stages/windows/windows_options.h"

#include "stages/pae/pae_options.h"

namespace comand::stages {

void WindowsOptions::Check(const ConfigNode& windows) const {
  CheckGt(windows, "train_stride", train_stride, 0);
}

Json WindowsOptions::ToJson() const {
  return {{"train_stride", train_stride}, {"window_length", window_length}};
}

WindowsOptions ReadWindowsOptions(const Config& config) {
  const ConfigNode windows = config.Section("windows");
  WindowsOptions o;
  windows.Read("train_stride", &o.train_stride);
  windows.RejectUnknownKeys({"train_stride"});
  o.Check(windows);
  // The window length is the PAE's: read (and checked) with its options.
  o.window_length =
      static_cast<int>(ReadPaeOptions(config.Section("pae")).window_length);
  return o;
}

}  // namespace comand::stages
