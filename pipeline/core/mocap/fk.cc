#include "pipeline/core/mocap/fk.h"

#include <cmath>

namespace comand::mocap {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// World rotation and translation of one joint, kept apart (not Isometry3d) so
// the per-frame loop stays plain 3x3 arithmetic.
struct Pose {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
};

// Local poses composed into world poses for one frame; `poses` has one entry
// per joint.
void FramePoses(const BvhClip& clip,
                const double* values,
                std::vector<Pose>* poses) {
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    const BvhJoint& joint = clip.joints[j];
    const Eigen::Matrix3d rotation = LocalRotation(joint, values);
    const Eigen::Vector3d translation = LocalTranslation(joint, values);
    Pose& pose = (*poses)[j];
    if (joint.parent < 0) {
      pose.rotation = rotation;
      pose.translation = translation;
    } else {
      const Pose& parent = (*poses)[joint.parent];
      pose.rotation.noalias() = parent.rotation * rotation;
      pose.translation = parent.translation + parent.rotation * translation;
    }
  }
}

}  // namespace

Eigen::Matrix3d AxisRotation(int axis, double degrees) {
  const double radians = degrees * kDegToRad;
  const double c = std::cos(radians), s = std::sin(radians);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0:
      r << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case 1:
      r << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    default:
      r << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return r;
}

Eigen::Matrix3d LocalRotation(const BvhJoint& joint,
                              const double* frame_values) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    const BvhChannel channel = joint.channels[c];
    if (!IsRotation(channel)) continue;
    const int axis =
        static_cast<int>(channel) - static_cast<int>(BvhChannel::kXrotation);
    rotation =
        rotation * AxisRotation(axis, frame_values[joint.first_channel + c]);
  }
  return rotation;
}

Eigen::Vector3d LocalTranslation(const BvhJoint& joint,
                                 const double* frame_values) {
  Eigen::Vector3d translation = joint.offset;
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    const BvhChannel channel = joint.channels[c];
    if (IsRotation(channel)) continue;
    translation[static_cast<int>(channel)] =
        frame_values[joint.first_channel + c];
  }
  return translation;
}

std::vector<Eigen::Isometry3d> ComputeWorldTransforms(const BvhClip& clip,
                                                      int frame) {
  std::vector<Pose> poses(clip.joints.size());
  FramePoses(clip, clip.channels.row(frame).data(), &poses);
  std::vector<Eigen::Isometry3d> transforms(poses.size());
  for (size_t j = 0; j < poses.size(); ++j) {
    transforms[j].setIdentity();
    transforms[j].linear() = poses[j].rotation;
    transforms[j].translation() = poses[j].translation;
  }
  return transforms;
}

RowMatrixXd ComputeWorldPositions(const BvhClip& clip) {
  const int num_joints = static_cast<int>(clip.joints.size());
  RowMatrixXd positions(clip.NumFrames(), 3 * num_joints);
  std::vector<Pose> poses(num_joints);
  for (int t = 0; t < clip.NumFrames(); ++t) {
    FramePoses(clip, clip.channels.row(t).data(), &poses);
    for (int j = 0; j < num_joints; ++j) {
      positions.row(t).segment<3>(3 * j) = poses[j].translation.transpose();
    }
  }
  return positions;
}

}  // namespace comand::mocap
