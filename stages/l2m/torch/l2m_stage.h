#pragma once
// clang-format off
// The `l2m` stage (inputs ingest, latents; models.md §3) and the data both
// dual-encoder stages read.
//
// `l2m` trains the Latent-to-Motion regressor on the train-split clips with
// 40 <= N < 200 frames (clips with non-finite features skipped), validates
// on the val-split clips after every epoch (the inference path
// SL1(D(E_lat(l̃)), x̃), no blanks, crop at 0), checkpoints every epoch and
// keeps the best validation epoch. Clips longer than l2m.max_frames are
// cropped to it at a random offset that is a multiple of 20 frames, with the
// run of latents the crop covers. Outputs:
//   l2m/model.pt    the kept weights (torch::save of L2mModel)
//   l2m/model.json  the sizes to rebuild it (LoadL2mModel, l2m_model.h)
//   l2m/train.json  per epoch {epoch, steps, train_loss, val_loss}, the kept
//                   epoch, parameter and clip counts
// clang-format on

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"
#include "pipeline/engine/stage.h"
#include "stages/ingest/motion_store.h"

namespace comand::torch_stages {

// latents/latents.h5, as the dual-encoder stages use it.
struct LatentTable {
  RowMatrixXf norm;                    // /afb_norm [R, 3C]
  Eigen::VectorXf mean, std;           // /afb_mean, /afb_std [3C]
  Eigen::VectorXf blank;               // −mean/std: the raw-zero latent
  std::vector<int64_t> motion_offset;  // [M+1]
  int64_t dim() const { return norm.cols(); }
};
LatentTable ReadLatentTable(const std::string& path);

// One usable clip: a motion of the store with its latent rows.
struct DualClip {
  int32_t motion = -1;
  int64_t frames = 0;        // N
  int64_t latent_begin = 0;  // first row in LatentTable::norm
  int64_t latents = 0;       // J = NumLatents(N)
};

// The clips of `split` with 40 <= N < 200 and finite features. Throws
// InputError naming `latents_path` when a motion's latent count is not
// NumLatents(N).
std::vector<DualClip> SelectClips(const stages::MotionStore& store,
                                  const LatentTable& latents,
                                  stages::Split split,
                                  const std::string& latents_path);

StageReport RunL2mStage(const RunContext& context);

}  // namespace comand::torch_stages
