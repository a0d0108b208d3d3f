#include "ik/analytic_ik.h"

#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "ik/solver.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/motion/recover.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::ik {
namespace {

using motion::testing::LoadSampleF32;

TEST(QuatBetween, MatchesReferenceRows) {
  double q[4];
  const double x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
  QuatBetween(x, z, q);  // golden d_quat row 1: -90° about Y
  EXPECT_NEAR(q[0], 0.70710678, 1e-8);
  EXPECT_NEAR(q[2], -0.70710678, 1e-8);
  const double z2[3] = {0, 0, 2}, x3[3] = {3, 0, 0};
  QuatBetween(z2, x3, q);
  EXPECT_NEAR(q[0], 0.70710678, 1e-8);
  EXPECT_NEAR(q[2], 0.70710678, 1e-8);
}

TEST(QuatBetween, GuardsDegenerateInput) {
  double q[4];
  const double a[3] = {0, 1, 0}, b[3] = {0, -2, 0}, zero[3] = {0, 0, 0};
  QuatBetween(a, b, q);  // antiparallel: a finite 180° turn
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  double out[3];
  QuatRotate(q, a, out);
  EXPECT_NEAR(out[1], -1.0, 1e-12);
  QuatBetween(a, zero, q);
  EXPECT_EQ(q[0], 1.0);
}

// Ground truth: the positions the official features of 012314 decode to
// (recover_from_ric; equal to new_joints/012314 to 1.2e-7), 170 frames.
class RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    official_ = new RowMatrixXf(LoadSampleF32("new_joint_vecs/012314.npy"));
    joints_ =
        new RowMatrixXd(motion::RecoverFromRic(*official_).cast<double>());
  }
  static void TearDownTestSuite() {
    delete official_;
    delete joints_;
  }
  static RowMatrixXf* official_;
  static RowMatrixXd* joints_;
};
RowMatrixXf* RoundTrip::official_ = nullptr;
RowMatrixXd* RoundTrip::joints_ = nullptr;

TEST_F(RoundTrip, FkReproducesInputPositions) {
  const SkeletonMotion m = AnalyticIk(*joints_);
  const RowMatrixXd fk = ForwardKinematics(m.root_positions, m.local_rotations);
  const double mpjpe = Mpjpe(fk, *joints_);
  std::cout << "[ ik       ] analytic round-trip MPJPE " << 1e3 * mpjpe << " mm"
            << std::endl;
  EXPECT_LT(mpjpe, 0.05e-3);
}

// Joints whose rotation is relative to the root heading r (the first bones
// of the chains, quirk Q5): only their 6D depends on the heading.
bool HeadingRelative(int j) {
  return j == 1 || j == 2 || j == 3 || j == 13 || j == 14;
}

// The 263-d of the analytic fit vs the official rotation dims 67–192.
// The official features were encoded from the 171-frame raw clip; ours
// from the 170 decoded frames. The root heading r is a Gaussian (σ = 20,
// radius 80, mode "nearest") over the whole clip (quirk Q3), so near the
// end of the clip the two headings differ: the last raw frame is missing
// from our input, so every frame t ≥ 170 − 80 = 90 sees a different border
// (its kernel reaches frame 170, which the official encoding had and we
// replace by a copy of frame 169). Only the 6D of the heading-relative joints
// (1, 2, 3, 13, 14) depends on r; for them the differences grow smoothly toward
// the end and pass 1e-4 from frame kHeadingFrames = 117 on (measured: every
// frame 117–168 differs, up to 1.3e-2 at frame 168, as golden/README.md reports
// for b_features; no earlier frame does). All other joints, in every frame,
// match to 1e-5.
constexpr int kHeadingFrames = 117;
TEST_F(RoundTrip, FeaturesMatchOfficialRotations) {
  const IkOptions options = [] {
    IkOptions o;
    o.method = "analytic";
    return o;
  }();
  const IkFit fit = FitMotion(*joints_, options, "012314");
  ASSERT_EQ(fit.features.rows(), 169);
  double max_other = 0.0, max_heading_early = 0.0, max_heading_late = 0.0;
  int first_bad = -1, num_bad = 0;
  for (Eigen::Index t = 0; t < fit.features.rows(); ++t) {
    double frame_heading = 0.0;
    for (int j = 1; j < kNumJoints; ++j) {
      for (int k = 0; k < 6; ++k) {
        const int d = motion::Rot6dIndex(j) + k;
        const double e = std::abs(static_cast<double>(fit.features(t, d)) -
                                  (*official_)(t, d));
        if (HeadingRelative(j)) {
          frame_heading = std::max(frame_heading, e);
        } else {
          max_other = std::max(max_other, e);
        }
      }
    }
    if (frame_heading > 1e-4) {
      if (first_bad < 0) first_bad = static_cast<int>(t);
      ++num_bad;
    }
    if (t < kHeadingFrames) {
      max_heading_early = std::max(max_heading_early, frame_heading);
    } else {
      max_heading_late = std::max(max_heading_late, frame_heading);
    }
  }
  std::cout << "[ ik       ] rot6d max err: other joints " << max_other
            << ", heading joints frames < " << kHeadingFrames << " "
            << max_heading_early << ", later " << max_heading_late
            << ", first frame > 1e-4: " << first_bad << std::endl;
  EXPECT_LE(max_other, 1e-4);
  EXPECT_LE(max_heading_early, 1e-4);
  EXPECT_EQ(first_bad, kHeadingFrames);
  EXPECT_EQ(num_bad, 169 - kHeadingFrames);  // one contiguous tail
}

// The fit's own rotations are the HumanML3D ones: on the canonical input
// their 6D equals the official rotation dims for every joint that is not
// relative to the heading (those also differ at frame 0, where the features
// force r[0] to the identity, quirk Q2, and the IK does not).
TEST_F(RoundTrip, OwnRotationsAreHumanMl3dRotations) {
  const SkeletonMotion m = AnalyticIk(*joints_);
  const RowMatrixXd cont6d = RotationsToCont6d(m.local_rotations);
  double max_err = 0.0;
  for (Eigen::Index t = 0; t + 1 < joints_->rows(); ++t) {
    for (int j = 1; j < kNumJoints; ++j) {
      if (HeadingRelative(j)) continue;
      for (int k = 0; k < 6; ++k) {
        max_err =
            std::max(max_err,
                     std::abs(cont6d(t, 6 * j + k) -
                              (*official_)(t, motion::Rot6dIndex(j) + k)));
      }
    }
  }
  std::cout << "[ ik       ] own 6D vs official rot dims (non-heading joints) "
            << max_err << std::endl;
  EXPECT_LE(max_err, 1e-4);
}

// new_joints/012314 already has the target bone lengths, so the analytic
// fit reproduces it and its 263-d is process_file of it: golden (b), within
// the golden README's tolerances.
TEST(AnalyticIk, FeaturesMatchGoldenB) {
  const RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>();
  IkOptions options;
  options.method = "analytic";
  const IkFit fit = FitMotion(joints, options, "012314");
  const RowMatrixXf golden = LoadSampleF32("golden/b_features.npy");
  using motion::testing::MaxAbsDiff;
  EXPECT_LE(MaxAbsDiff(fit.features, golden, 0, 4), 1e-5);
  EXPECT_LE(MaxAbsDiff(fit.features, golden, 4, 67), 2e-5);
  EXPECT_LE(MaxAbsDiff(fit.features, golden, 67, 193), 5e-5);
  EXPECT_LE(MaxAbsDiff(fit.features, golden, 193, 259), 2e-5);
  EXPECT_EQ(MaxAbsDiff(fit.features, golden, 259, 263), 0.0);
}

TEST(AnalyticIk, KeepsQuaternionHemisphere) {
  const RowMatrixXd joints =
      motion::RecoverFromRic(LoadSampleF32("new_joint_vecs/012314.npy"))
          .cast<double>();
  const SkeletonMotion m = AnalyticIk(joints);
  for (Eigen::Index t = 1; t < joints.rows(); ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_GE(m.local_rotations.row(t).segment<4>(4 * j).dot(
                    m.local_rotations.row(t - 1).segment<4>(4 * j)),
                0.0);
    }
  }
}

}  // namespace
}  // namespace comand::ik
