#pragma once
// Decoding HumanML3D features back to joint positions (humanml3d-format.md
// §8): the root trajectory, the RIC path (how the dataset's new_joints were
// made) and the rotation path (FK on the target skeleton). float32 like the
// reference's torch code; cumulative sums accumulate in float64 as torch's
// CPU cumsum does.
//
// Input features are [T', 263] f32 row-major (feature_layout.h); output
// positions are [T', 66] f32 row-major, joint j of frame t in columns
// 3j..3j+2, metres, Y up. NaN features give NaN positions (no guard).

#include <string>

#include "pipeline/core/eigen_types.h"

namespace comand::motion {

// The root of every frame, recovered from dims 0..3 (§8.1).
struct RootTrajectory {
  // [T', 4] f32: qr[t] = (cos a[t], 0, sin a[t], 0) with a the exclusive
  // cumsum of F[:, 0]; the canonicalising heading r (up to Q4 sign flips).
  RowMatrixXf rotations;
  // [T', 3] f32, m: root x, z integrated from F[:, 1:3]; y = F[t, 3].
  RowMatrixXf positions;
};

// §8.1 recover_root_rot_pos. Throws InputError(source, "features", ...)
// unless `features` has 263 columns.
RootTrajectory RecoverRootRotPos(const RowMatrixXf& features,
                                 const std::string& source = "");

// §8.2 recover_from_ric: RIC positions rotated by qinv(qr[t]) plus the root
// x, z; joint 0 is the root. [T', 263] → [T', 66]. Throws like
// RecoverRootRotPos.
RowMatrixXf RecoverFromRic(const RowMatrixXf& features,
                           const std::string& source = "");

// §8.3 recover_from_rot: FK with rotation matrices from the 6D dims along the
// kinematic chains, using the target skeleton offsets (skeleton.h) and the
// root from RecoverRootRotPos. [T', 263] → [T', 66]. Throws like
// RecoverRootRotPos.
RowMatrixXf RecoverFromRot(const RowMatrixXf& features,
                           const std::string& source = "");

}  // namespace comand::motion
