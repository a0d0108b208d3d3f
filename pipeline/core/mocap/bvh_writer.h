#pragma once
// BVH export of motion on the 22-joint HumanML3D skeleton
// (pipeline/core/motion/skeleton.h): the format Blender, MotionBuilder and
// this module's parser read. Joint names are kJointNames, so the "humanml3d"
// mapping reads the file back.

#include <string>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/frame_rate.h"

namespace comand::mocap {

struct BvhWriteOptions {
  double fps = kFps;     // frame rate; Frame Time = 1 / fps seconds
  double scale = 100.0;  // input units (metres) → file units (centimetres)
  int precision = 6;     // digits after the decimal point of every value
};

// Rotation matrix → ZXY Euler angles (z, x, y) in degrees such that
// rotation = Rz(z) · Rx(x) · Ry(y) (column vectors), x in [-90, 90]. At
// gimbal lock (|x| = 90) y is 0. `rotation` must be orthonormal.
Eigen::Vector3d RotationToEulerZxy(const Eigen::Matrix3d& rotation);

// BVH text of T frames on the HumanML3D skeleton, joints written depth-first
// from the pelvis. The pelvis has 6 channels "Xposition Yposition Zposition
// Zrotation Xrotation Yrotation", every other joint 3 "Zrotation Xrotation
// Yrotation" (degrees); leaves (head, feet, wrists) end in an End Site at half
// their own offset, so Blender draws a bone for them.
//   offsets         [22, 3] metres: joint j's offset from its parent, in the
//                   parent's frame (the rest pose). Row 0 is unused: the
//                   pelvis OFFSET is written as 0 0 0 and its position
//                   channels carry root_positions (they replace the OFFSET).
//   root_positions  [T, 3] metres: pelvis world position per frame.
//   local_rotations [T, 22 * 9]: parent_from_joint rotation of joint j at
//                   frame t, row-major 3x3 at columns 9j..9j+8, i.e. a
//                   (T, 22, 3, 3) C-order array; joint 0's is
//                   world_from_pelvis. Orthonormal.
// Shapes and T >= 1 are CHECKed (a caller bug, not input).
std::string FormatHumanMl3dBvh(const RowMatrixXd& offsets,
                               const RowMatrixXd& root_positions,
                               const RowMatrixXd& local_rotations,
                               const BvhWriteOptions& options = {});

// FormatHumanMl3dBvh written to `path` with WriteFileAtomic (plain text, no
// gzip). Throws InputError naming `path` on I/O failure.
void WriteHumanMl3dBvh(const std::string& path,
                       const RowMatrixXd& offsets,
                       const RowMatrixXd& root_positions,
                       const RowMatrixXd& local_rotations,
                       const BvhWriteOptions& options = {});

}  // namespace comand::mocap
