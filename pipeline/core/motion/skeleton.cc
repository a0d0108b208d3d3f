#include "pipeline/core/motion/skeleton.h"

namespace comand::motion {

const std::array<const char*, kNumJoints> kJointNames = {
    "pelvis",        "left_hip",       "right_hip",    "spine1",
    "left_knee",     "right_knee",     "spine2",       "left_ankle",
    "right_ankle",   "spine3",         "left_foot",    "right_foot",
    "neck",          "left_collar",    "right_collar", "head",
    "left_shoulder", "right_shoulder", "left_elbow",   "right_elbow",
    "left_wrist",    "right_wrist"};

std::array<float, 3> TargetOffset(int joint) {
  const auto& d = kRawOffsets[joint];
  const float l = kTargetBoneLengths[joint];
  return {d[0] * l, d[1] * l, d[2] * l};
}

}  // namespace comand::motion
