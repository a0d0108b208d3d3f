#pragma once
// The `windows` stage: the two window sets of stages/windows/windows.h into
// `windows/windows.h5` (architecture.md §4):
//   /train/motion  [N] i32   /train/centre  [N] i32   /train/clamped  [N] i32
//   /latent/motion [M] i32   /latent/centre [M] i32   /latent/clamped [M] i32
//   attributes on "/": window_length, train_stride
// Options: windows.train_stride (frames between training-window centres);
// the window length is pae.window_length (a parameter of both stages).

#include <memory>

#include "pipeline/engine/stage.h"

namespace comand::stages {

struct WindowsOptions {
  int train_stride = 1;    // frames between training-window centres (5 on CPU)
  int window_length = 41;  // pae.window_length: Tw, odd (2 s at 20 fps + 1)
  void Check(const ConfigNode& windows) const;
};
WindowsOptions ReadWindowsOptions(const Config& config);

std::unique_ptr<Stage> MakeWindowsStage(const Config& config);

}  // namespace comand::stages
