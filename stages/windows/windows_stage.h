#pragma once
// clang-format off
// The `windows` stage: the two window sets of stages/windows/windows.h into
// `windows/windows.h5` (architecture.md §4):
//   /train/motion  [N] i32   /train/centre  [N] i32   /train/clamped  [N] i32
//   /latent/motion [M] i32   /latent/centre [M] i32   /latent/clamped [M] i32
//   attributes on "/": window_length, train_stride
// Inputs: ingest. Options: stages/windows/windows_options.h (the window
// length is pae.window_length, a parameter of both stages).
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::stage::windows {

StageSpec Spec();
StageReport Run(const RunContext& context);

}  // namespace comand::stage::windows
