#include "ik/ik_costs.h"

#include <glog/logging.h>

namespace comand::ik {

JointPath PositionPath(int joint) {
  CHECK(joint >= 0 && joint < kNumJoints);
  std::array<int, kMaxPositionDepth + 1> up{};
  int n = 0;
  for (int j = joint; j > 0; j = motion::kParents[j]) up[n++] = j;
  JointPath path;
  path.depth = n;
  for (int i = 0; i < n; ++i) {
    path.joints[i] = up[n - 1 - i];
    // Root side first, so the rotation parent is either r or element i − 1.
    const int rp = kRotationParents[path.joints[i]];
    path.from_root[i] = rp == 0;
    if (i > 0 && rp != 0) CHECK_EQ(rp, path.joints[i - 1]);
  }
  return path;
}

JointPath RotationPath(int joint) {
  CHECK(joint >= 1 && joint < kNumJoints);
  std::array<int, kMaxRotationDepth> up{};
  int n = 0;
  for (int j = joint; j > 0; j = kRotationParents[j]) up[n++] = j;
  JointPath path;
  path.depth = n;
  for (int i = 0; i < n; ++i) {
    path.joints[i] = up[n - 1 - i];
    path.from_root[i] = i == 0;
  }
  return path;
}

ceres::CostFunction* CreateJointPositionCost(int joint,
                                             const double* target,
                                             const double* root_rotation,
                                             double weight) {
  const JointPath path = PositionPath(joint);
  switch (path.depth) {
#define COMAND_IK_POSITION_CASE(D, ...)                                  \
  case D:                                                                \
    return new ceres::                                                   \
        AutoDiffCostFunction<JointPositionCost<D>, 3, 3, ##__VA_ARGS__>( \
            new JointPositionCost<D>(path, target, root_rotation, weight));
    COMAND_IK_POSITION_CASE(0)
    COMAND_IK_POSITION_CASE(1, 4)
    COMAND_IK_POSITION_CASE(2, 4, 4)
    COMAND_IK_POSITION_CASE(3, 4, 4, 4)
    COMAND_IK_POSITION_CASE(4, 4, 4, 4, 4)
    COMAND_IK_POSITION_CASE(5, 4, 4, 4, 4, 4)
    COMAND_IK_POSITION_CASE(6, 4, 4, 4, 4, 4, 4)
    COMAND_IK_POSITION_CASE(7, 4, 4, 4, 4, 4, 4, 4)
#undef COMAND_IK_POSITION_CASE
  }
  LOG(FATAL) << "position path of joint " << joint << " too deep";
  return nullptr;
}

ceres::CostFunction* CreateTwistCost(int joint,
                                     const double* root_rotation,
                                     double weight) {
  const JointPath path = RotationPath(joint);
  switch (path.depth) {
#define COMAND_IK_TWIST_CASE(D, ...)                                      \
  case D:                                                                 \
    return new ceres::AutoDiffCostFunction<TwistCost<D>, 1, __VA_ARGS__>( \
        new TwistCost<D>(path, root_rotation, weight));
    COMAND_IK_TWIST_CASE(1, 4)
    COMAND_IK_TWIST_CASE(2, 4, 4)
    COMAND_IK_TWIST_CASE(3, 4, 4, 4)
    COMAND_IK_TWIST_CASE(4, 4, 4, 4, 4)
    COMAND_IK_TWIST_CASE(5, 4, 4, 4, 4, 4)
#undef COMAND_IK_TWIST_CASE
  }
  LOG(FATAL) << "rotation path of joint " << joint << " too deep";
  return nullptr;
}

}  // namespace comand::ik
