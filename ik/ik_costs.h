#pragma once
// clang-format off
// Ceres residuals of the IK fit (solver.h). Unknowns per frame t: the root
// position [3] and the local rotation Q[t, c] [4] (unit quaternion on
// ceres::QuaternionManifold) of every joint c = 1..21; the root rotation
// r[t] is held at the analytic heading (it only re-labels the first bone of
// each chain, positions do not depend on it). Conventions: skeleton_fk.h.
//
//   JointPositionCost   r = w_p · (FK_j(root, Q on j's path) − target_j)  [3]
//   TwistCost           r = w_tw · (u(W_c) · a_c)                          [1]
//   AccelerationCost<N> r = w · (x[t+1] − 2·x[t] + x[t−1])                 [N]
//
// W_c is the world rotation of bone c, u(W) its vector part and a_c the rest
// direction of the bone (raw offset): for W = swing ⊗ twist(a_c, θ),
// u·a_c = cos(swing/2)·sin(θ/2), zero exactly when the twist is zero, as in
// the analytic swing-only solution. The first two are autodiff functors
// with fixed sizes (one template instance per path depth); the acceleration
// term is linear and has its constant Jacobian written out.
// clang-format on

#include <array>
#include <tuple>

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include "ik/skeleton_fk.h"

namespace comand::ik {

// The joints whose local rotations move a joint (its ancestors below the
// pelvis and itself, root side first), and for each whether its rotation
// parent is the root rotation r (a chain start) or the previous element.
struct JointPath {
  int depth = 0;  // 0 for the pelvis, up to 7 (the wrists)
  std::array<int, 7> joints{};
  std::array<bool, 7> from_root{};
};
constexpr int kMaxPositionDepth = 7;
constexpr int kMaxRotationDepth = 5;

// Position path of `joint`: every ancestor contributes its bone.
JointPath PositionPath(int joint);
// Rotation path of `joint` (≥ 1): the joints whose Q compose into W_joint,
// from the chain start (which is relative to r) to `joint`.
JointPath RotationPath(int joint);

namespace internal {
template <typename T>
void ToT(const double* in, T* out, int n) {
  for (int k = 0; k < n; ++k) out[k] = T(in[k]);
}
}  // namespace internal

// Parameter blocks: root [3], then Q of path.joints[0..depth−1] [4 each];
// residual [3] in metres × weight.
template <int kDepth>
class JointPositionCost {
 public:
  JointPositionCost(const JointPath& path,
                    const double* target,
                    const double* root_rotation,
                    double weight)
      : path_(path), weight_(weight) {
    for (int k = 0; k < 3; ++k) target_[k] = target[k];
    for (int k = 0; k < 4; ++k) root_rotation_[k] = root_rotation[k];
    for (int i = 0; i < kDepth; ++i) {
      for (int k = 0; k < 3; ++k) {
        offsets_[i][k] = TargetOffset(path.joints[i])[k];
      }
    }
  }

  template <typename T, typename... Blocks>
  bool operator()(const T* root, Blocks... blocks) const {
    static_assert(sizeof...(Blocks) == kDepth + 1, "depth + residual");
    const T* quats[] = {blocks...};  // kDepth rotations, then the residual
    T* residual = std::get<kDepth>(std::forward_as_tuple(blocks...));
    T r[4];
    internal::ToT(root_rotation_, r, 4);
    T world[kDepth + 1][4];
    T position[3] = {root[0], root[1], root[2]};
    for (int i = 0; i < kDepth; ++i) {
      // from_root[0] is always true: a path starts at a chain start.
      const T* parent = path_.from_root[i] ? r : world[i > 0 ? i - 1 : 0];
      QuatMul(parent, quats[i], world[i]);
      T bone[3];
      QuatRotate(world[i], offsets_[i], bone);
      for (int k = 0; k < 3; ++k) position[k] += bone[k];
    }
    for (int k = 0; k < 3; ++k) {
      residual[k] = weight_ * (position[k] - target_[k]);
    }
    return true;
  }

 private:
  JointPath path_;
  double target_[3];
  double root_rotation_[4];
  double offsets_[kDepth + 1][3];  // target offsets of the path's bones
  double weight_;
};

// Parameter blocks: Q of path.joints[0..depth−1] [4 each]; residual [1].
template <int kDepth>
class TwistCost {
 public:
  TwistCost(const JointPath& path, const double* root_rotation, double weight)
      : path_(path), weight_(weight) {
    for (int k = 0; k < 4; ++k) root_rotation_[k] = root_rotation[k];
    const auto& axis = motion::kRawOffsets[path.joints[path.depth - 1]];
    for (int k = 0; k < 3; ++k) axis_[k] = axis[k];
  }

  template <typename T, typename... Rest>
  bool operator()(const T* first, Rest... rest) const {
    static_assert(kDepth >= 1 && sizeof...(Rest) == kDepth, "depth + residual");
    const T* quats[] = {first, rest...};  // kDepth rotations, the residual
    T* residual = std::get<kDepth - 1>(std::forward_as_tuple(rest...));
    T w[4];
    internal::ToT(root_rotation_, w, 4);
    for (int i = 0; i < kDepth; ++i) {
      T next[4];
      QuatMul(w, quats[i], next);
      for (int k = 0; k < 4; ++k) w[k] = next[k];
    }
    residual[0] =
        weight_ * (w[1] * axis_[0] + w[2] * axis_[1] + w[3] * axis_[2]);
    return true;
  }

 private:
  JointPath path_;
  double root_rotation_[4];
  double axis_[3];
  double weight_;
};

// r = w·(x[t+1] − 2·x[t] + x[t−1]) over three blocks of size N (root
// positions N = 3, quaternions N = 4 in ambient coordinates).
template <int N>
class AccelerationCost : public ceres::SizedCostFunction<N, N, N, N> {
 public:
  explicit AccelerationCost(double weight) : weight_(weight) {}
  bool Evaluate(double const* const* x,
                double* residuals,
                double** jacobians) const override {
    for (int k = 0; k < N; ++k) {
      residuals[k] = weight_ * (x[0][k] - 2.0 * x[1][k] + x[2][k]);
    }
    if (jacobians == nullptr) return true;
    const double scale[3] = {weight_, -2.0 * weight_, weight_};
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      for (int i = 0; i < N * N; ++i) jacobians[b][i] = 0.0;
      for (int k = 0; k < N; ++k) jacobians[b][k * N + k] = scale[b];
    }
    return true;
  }

 private:
  double weight_;
};

// Factories: the Problem takes ownership of what they return. `target` [3]
// and `root_rotation` [4] are copied.
ceres::CostFunction* CreateJointPositionCost(int joint,
                                             const double* target,
                                             const double* root_rotation,
                                             double weight);
ceres::CostFunction* CreateTwistCost(int joint,
                                     const double* root_rotation,
                                     double weight);

}  // namespace comand::ik
