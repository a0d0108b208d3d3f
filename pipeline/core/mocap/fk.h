#pragma once
// Forward kinematics of a parsed BVH clip (SKELETON.md §1–3): world position
// of every joint in every frame, in the file's units and axes.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/mocap/bvh.h"

namespace comand::mocap {

// Rotation about the X, Y or Z axis (axis 0, 1, 2) by `degrees`, acting on
// column vectors (right-handed: Z by +90° takes +X to +Y).
Eigen::Matrix3d AxisRotation(int axis, double degrees);

// parent_from_joint rotation of `joint` at one frame: the product of its
// rotation channels in file order, R = R_first · R_second · R_third (column
// vectors, degrees). Identity for a joint without rotation channels.
// `frame_values` is one row of BvhClip::channels (all channels of the frame).
Eigen::Matrix3d LocalRotation(const BvhJoint& joint,
                              const double* frame_values);

// parent_from_joint translation of `joint` at one frame, file units. A
// position channel REPLACES the OFFSET on its axis (SKELETON.md §3.2); axes
// without a position channel keep the OFFSET.
Eigen::Vector3d LocalTranslation(const BvhJoint& joint,
                                 const double* frame_values);

// world_from_joint transforms of every joint at `frame` (0-based, in range),
// in joint order: world = parent_world · translate(t) · R. Roots compose from
// the identity, so a helper root such as joint_Root moves its subtree.
std::vector<Eigen::Isometry3d> ComputeWorldTransforms(const BvhClip& clip,
                                                      int frame);

// World positions of every joint in every frame: [frames, 3 * joints] in
// file units; joint j of frame t is at columns 3j..3j+2 (x, y, z).
RowMatrixXd ComputeWorldPositions(const BvhClip& clip);

}  // namespace comand::mocap
