#pragma once
// Resampling of per-frame joint positions to another frame rate by linear
// interpolation (SKELETON.md §7 step 4).

#include "pipeline/core/eigen_types.h"

namespace comand::mocap {

// Frames per second of a BVH "Frame Time" (seconds, > 0). BVH writers round
// the frame time (0.0333333 for 30 fps), so a rate within 1e-4 (relative) of
// a whole number is snapped to it; others are returned as 1 / frame_time.
double FpsFromFrameTime(double frame_time);

// Output frame count for `num_frames` (>= 1) source frames:
// M = floor((N - 1) · target_fps / source_fps) + 1, the frames at
// t = k / target_fps, k = 0..M-1, that fall within the clip (30 → 20 fps:
// N = 195 gives M = 130). Rates > 0.
int ResampledFrameCount(int num_frames, double source_fps, double target_fps);

// [N, D] frames at `source_fps` → [M, D] frames at `target_fps` (M as in
// ResampledFrameCount): output row k is the linear interpolation at source
// index s = k · source_fps / target_fps between rows floor(s) and
// floor(s) + 1, and exactly row s where s is whole. Positions only (a linear
// blend of angles would be wrong). Needs N >= 1 (CHECKed).
RowMatrixXd ResampleLinear(const RowMatrixXd& frames,
                           double source_fps,
                           double target_fps);

}  // namespace comand::mocap
