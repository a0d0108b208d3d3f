#pragma once
// Left/right mirroring of raw joint positions, as raw_pose_processing makes
// the M-clips (humanml3d-format.md §5, "Mirroring"): negate x, then swap the
// left and right joint lists. Mirror the raw joints and re-run the feature
// extraction; mirrored features are not a permutation of the originals
// (quirk Q7).

#include <string>

#include "pipeline/core/eigen_types.h"

namespace comand::motion {

// Mirrors [T, 3J] row-major positions (joint j in columns 3j..3j+2) with
// J = 22 (the body joints) or J = 52 (SMPL-H body + hands, whose hand lists
// are swapped as well when J > 24). Returns a new [T, 3J] array of the same
// dtype. Throws InputError(source, "joints", ...) for any other width.
RowMatrixXd MirrorJoints(const RowMatrixXd& joints,
                         const std::string& source = "");
RowMatrixXf MirrorJoints(const RowMatrixXf& joints,
                         const std::string& source = "");

}  // namespace comand::motion
