#pragma once
// clang-format off
// The torch stages of the manifold (run inside the plugin):
//
// `pae` trains the Periodic Autoencoder on the training windows
// (windows/windows.h5 /train) of the motion store, validates on the latent
// windows of the validation motions after every epoch, checkpoints every
// epoch (resuming after a kill from the last one) and keeps the weights of
// the best validation epoch. Outputs:
//   pae/model.pt    the kept weights (torch::save of PeriodicAutoencoder)
//   pae/train.json  per epoch {epoch, steps, train_loss, val_loss}, the kept
//                   epoch, parameter and window counts
//
// `latents` encodes every latent window (one per second of every motion)
// with the kept PAE. Output latents/latents.h5:
//   /afb            [N, 3C] f32  raw A, F, B of each latent window
//   /afb_norm       [N, 3C] f32  (afb - afb_mean) / afb_std
//   /afb_mean       [3C] f32     per-dim mean over the training motions'
//   latents /afb_std        [3C] f32     per-dim std (population) over them,
//   floored at 1e-6 /phase          [N, C] f32   P in (-0.5, 0.5]
//   /window_motion  [N] i32      motion index in ingest/motions.h5
//   /window_centre  [N] i32      centre frame
//   /window_clamped [N] i32      edge-replicated frames
//   /motion_offset  [M+1] i64    motion m's latent sequence is rows [off[m],
//   off[m+1])
// A blank latent is the raw zero vector, -afb_mean/afb_std normalised
// (models.md §1.4).
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::torch_stages {

StageReport RunPaeStage(const RunContext& context);
StageReport RunLatentsStage(const RunContext& context);

}  // namespace comand::torch_stages
