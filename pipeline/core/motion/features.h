#pragma once
// HumanML3D feature extraction: 22 joint positions per frame → the 263-dim
// per-frame features (humanml3d-format.md §6, the reference's process_file).
//
// Positions are in metres, Y up. A joint array is [T, 66] row-major: frame t
// is row t and joint j sits in columns 3j..3j+2 (x, y, z), which is numpy's
// (T, 22, 3) C-order layout viewed as (T, 66).
//
// The reference's quirks are reproduced on purpose (§9): the IK heading uses
// the other "across" formula (Q1), r[0] is the identity (Q2), the heading is
// smoothed over the whole clip (Q3), feature 0 ignores the sign of dq.w (Q4),
// and nothing guards against NaN (Q6): degenerate geometry (a zero-length
// bone, zero across vector, antiparallel qbetween) yields NaN features, which
// the Mean/Std computation later skips (stats.h).

#include <string>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/motion/quaternion.h"

namespace comand::motion {

struct FeatureOptions {
  // m²: a foot joint is in contact when its squared per-frame displacement
  // is < this (HumanML3D 0.002; KIT-ML uses 0.05).
  double foot_threshold = 0.002;
  std::string source;  // the input's name (file or clip id) for messages
  // Throws InputError(source, "foot_threshold", ...) unless finite and > 0.
  void Check() const;
};

// Optional intermediates of ExtractFeatures (the goldens test them). All
// [T, ...] with the input's T frames, row-major, joint j at cols 3j..3j+2.
struct FeatureExtras {
  // [T, 66] f64: N, the retargeted joints before floor/XZ/facing (§6.1).
  RowMatrixXd uniform_skeleton;
  // [T, 66] f32: G, floored, frame-0 root at the XZ origin, facing +Z (§6.4).
  RowMatrixXf global_positions;
  // [T, 66] f32: L, root-relative in the heading frame (§6.10).
  RowMatrixXf local_positions;
  // [T, 3] f64: the smoothed, renormalised IK forward vectors f_t (§6.6).
  RowMatrixXd forward_smoothed;
  // [T, 88] f32: Q[t, j] at cols 4j..4j+3 as (w, x, y, z); Q[t, 0] = r[t]
  // with r[0] = identity (§6.6–6.7).
  RowMatrixXf quaternions;
  float scale = 0.0f;          // retarget ratio s (§6.1), float32
  double floor_height = 0.0;   // h subtracted from every y (m, §6.2)
  Quatf facing = QIdentity();  // q0: the frame-0 facing rotation (§6.4)
};

// Features of one clip: `joints` [T, 66] f64 (T ≥ 2) → [T − 1, 263] f32 in the
// layout of feature_layout.h. Throws InputError(options.source, "joints", ...)
// for a width other than 66, T < 2, non-finite input or invalid options.
// With `extras` non-null, also fills the intermediates.
RowMatrixXf ExtractFeatures(const RowMatrixXd& joints,
                            const FeatureOptions& options = {},
                            FeatureExtras* extras = nullptr);

// Step §6.1 alone: retargets [T, 66] f64 joints to the target skeleton. Bone
// lengths come from frame 0; the root trajectory is scaled by
// s = (Lt[5] + Lt[8]) / (Ls[5] + Ls[8]) (float32, right leg only, quirk Q7);
// every bone keeps its per-frame direction and gets the target length.
// Returns [T, 66] f64 and s in *scale when non-null. Input is not checked.
RowMatrixXd RetargetToUniformSkeleton(const RowMatrixXd& joints,
                                      float* scale = nullptr);

}  // namespace comand::motion
