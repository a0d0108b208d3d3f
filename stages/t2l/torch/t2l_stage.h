#pragma once
// The `t2l` stage (inputs ingest, latents; models.md §4): trains the
// Text-to-Latent dual encoder on the train-split clips with 40 <= N < 200
// frames that have a usable caption. A sample is a clip; each time it is
// drawn one of its captions is picked uniformly. A caption with a time range
// [start, end) (20 fps, kept when 40 <= length < 200 frames) targets the run
// of the clip's latents from round(start·20 / 20) of length
// NumLatents(length), clamped to the clip's latents (latents.h5 holds only
// whole-clip latents). Validation after every epoch: the inference path
// SL1(D(E_txt(text)), l̃) on the val-split clips with their first usable
// caption. Outputs:
//   t2l/model.pt, t2l/model.json (LoadT2lModel, t2l_model.h),
//   t2l/train.json  per epoch {epoch, steps, train_loss, val_loss}, the kept
//                   epoch, parameter and clip counts

#include "pipeline/engine/stage.h"

namespace comand::torch_stages {

StageReport RunT2lStage(const RunContext& context);

}  // namespace comand::torch_stages
