#pragma once
// BVH export of a fitted motion (skeleton_fk.h convention) on the target
// skeleton, through mocap::WriteHumanMl3dBvh, so users can open fits in
// Blender.
//
// BVH rotates a joint's children with the joint's own rotation, while the
// HumanML3D convention gives every bone its own rotation. The conversion:
// - a joint with one child c gets the world rotation W[c] of that child's
//   bone (exact, twist included); a leaf gets its own bone's W;
// - the pelvis (children 1, 2, 3) and spine3 (12, 13, 14) get the rotation
//   that best maps the rest directions of their children's bones onto the
//   fitted ones (Kabsch, per frame), and those children's OFFSETs are the
//   clip's mean fitted bone vector in that rotated frame, rescaled to the
//   target length. For a rigid pelvis and upper chest (SMPL-derived
//   motions) the BVH reproduces the fit's positions; otherwise the error is
//   the non-rigidity of those two joints (BvhPositions measures it).

#include <string>

#include "ik/analytic_ik.h"
#include "pipeline/core/eigen_types.h"
#include "pipeline/core/mocap/bvh_writer.h"

namespace comand::ik {

// The skeleton and per-frame rotations a BVH file of `motion` holds.
struct BvhMotion {
  RowMatrixXd offsets;          // [22, 3] m: OFFSET of each joint (row 0 = 0)
  RowMatrixXd root_positions;   // [T, 3] m
  RowMatrixXd local_rotations;  // [T, 198]: parent_from_joint 3×3 row-major
};

// Converts a fitted motion (T ≥ 1) to BVH joint rotations (see above).
BvhMotion ToBvhMotion(const SkeletonMotion& motion);

// World joint positions [T, 66] of a BvhMotion (BVH forward kinematics).
RowMatrixXd BvhPositions(const BvhMotion& bvh);

// Writes `motion` as a BVH file (20 fps, centimetres by default). Throws
// InputError naming `path` on I/O failure.
void WriteFitBvh(const std::string& path,
                 const SkeletonMotion& motion,
                 const mocap::BvhWriteOptions& options = {});

}  // namespace comand::ik
