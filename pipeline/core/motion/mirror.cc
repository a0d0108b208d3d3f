#include "pipeline/core/motion/mirror.h"

#include <array>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::motion {
namespace {

// SMPL-H hand lists swapped when an array has more than 24 joints (§5).
constexpr std::array<int, 15> kMirrorLeftHand = {
    22, 23, 24, 34, 35, 36, 25, 26, 27, 31, 32, 33, 28, 29, 30};
constexpr std::array<int, 15> kMirrorRightHand = {
    43, 44, 45, 46, 47, 48, 40, 41, 42, 37, 38, 39, 49, 50, 51};
constexpr int kNumSmplhJoints = 52;

template <typename Matrix>
Matrix Mirror(const Matrix& joints, const std::string& source) {
  const Eigen::Index num_joints = joints.cols() / 3;
  if (joints.cols() % 3 != 0 ||
      (num_joints != kNumJoints && num_joints != kNumSmplhJoints)) {
    throw InputError(
        source,
        "joints",
        "expected shape [T, 66] or [T, 156] (22 or 52 joints × xyz), got [" +
            std::to_string(joints.rows()) + ", " +
            std::to_string(joints.cols()) + "]");
  }
  Matrix out = joints;
  for (Eigen::Index j = 0; j < num_joints; ++j)
    out.col(3 * j) = -joints.col(3 * j);
  const Matrix negated = out;
  auto swap = [&](int a, int b) {
    out.template middleCols<3>(3 * a) = negated.template middleCols<3>(3 * b);
    out.template middleCols<3>(3 * b) = negated.template middleCols<3>(3 * a);
  };
  for (size_t i = 0; i < kMirrorLeft.size(); ++i)
    swap(kMirrorLeft[i], kMirrorRight[i]);
  if (num_joints > 24) {
    for (size_t i = 0; i < kMirrorLeftHand.size(); ++i)
      swap(kMirrorLeftHand[i], kMirrorRightHand[i]);
  }
  return out;
}

}  // namespace

RowMatrixXd MirrorJoints(const RowMatrixXd& joints, const std::string& source) {
  return Mirror(joints, source);
}
RowMatrixXf MirrorJoints(const RowMatrixXf& joints, const std::string& source) {
  return Mirror(joints, source);
}

}  // namespace comand::motion
