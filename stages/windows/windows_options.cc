#include "stages/windows/windows_options.h"

#include "stages/pae/pae_options.h"

namespace comand::stages {

const OptionList<WindowsOptions>& WindowsOptionFields() {
  using O = WindowsOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O,
                             train_stride,
                             "frames between training-window centres (1 in "
                             "the paper, 5 on CPU)")
                   .Gt(0))
          .Add(
              COMAND_NOT_KEY(O, window_length, "pae.window_length").InParams());
  return list;
}

std::vector<OptionDoc> WindowsOptionDocs() {
  return WindowsOptionFields().Docs("windows");
}

void WindowsOptions::Check(const ConfigNode& windows) const {
  WindowsOptionFields().CheckRanges(*this, windows);
}

Json WindowsOptions::ToJson() const {
  return WindowsOptionFields().ToJson(*this);
}

WindowsOptions ReadWindowsOptions(const Config& config) {
  WindowsOptions o = WindowsOptionFields().Read(config.Section("windows"));
  // The window length is the PAE's: read (and checked) with its options.
  o.window_length =
      static_cast<int>(ReadPaeOptions(config.Section("pae")).window_length);
  return o;
}

}  // namespace comand::stages
