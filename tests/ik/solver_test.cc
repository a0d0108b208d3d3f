#include "ik/solver.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/recover.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::ik {
namespace {

// Clean motion on the target skeleton: FK of the analytic IK of 012314's
// decoded positions (170 frames).
RowMatrixXd CleanMotion() {
  const RowMatrixXd joints =
      motion::RecoverFromRic(
          motion::testing::LoadSampleF32("new_joint_vecs/012314.npy"))
          .cast<double>();
  const SkeletonMotion m = AnalyticIk(joints);
  return ForwardKinematics(m.root_positions, m.local_rotations);
}

// `clean` with every bone scaled by a fixed factor in [1 − bone_error,
// 1 + bone_error] and N(0, noise²) added to every coordinate (seeded).
RowMatrixXd Corrupt(const RowMatrixXd& clean,
                    double noise,
                    double bone_error,
                    uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> scale(1.0 - bone_error,
                                               1.0 + bone_error);
  std::normal_distribution<double> gauss(0.0, noise);
  double factor[kNumJoints];
  for (double& f : factor) f = scale(rng);
  RowMatrixXd out(clean.rows(), clean.cols());
  for (Eigen::Index t = 0; t < clean.rows(); ++t) {
    out.row(t).segment<3>(0) = clean.row(t).segment<3>(0);
    for (int n = 1; n < kNumJoints; ++n) {
      const int c = kFkOrder[n], p = motion::kParents[c];
      out.row(t).segment<3>(3 * c) =
          out.row(t).segment<3>(3 * p) +
          factor[c] *
              (clean.row(t).segment<3>(3 * c) - clean.row(t).segment<3>(3 * p));
    }
  }
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] += gauss(rng);
  return out;
}

TEST(FitMotion, CeresBeatsNoisyInputAndAnalytic) {
  const RowMatrixXd clean = CleanMotion();
  const RowMatrixXd noisy = Corrupt(clean, 0.01, 0.05, 7);
  IkOptions analytic_options;
  analytic_options.method = "analytic";
  const IkFit analytic = FitMotion(noisy, analytic_options, "noisy");
  const IkFit ceres = FitMotion(noisy, IkOptions(), "noisy");

  const double mpjpe_noisy = Mpjpe(noisy, clean);
  const double mpjpe_analytic = Mpjpe(analytic.positions, clean);
  const double mpjpe_ceres = Mpjpe(ceres.positions, clean);
  const double jitter_analytic = MeanAcceleration(analytic.positions);
  const double jitter_ceres = MeanAcceleration(ceres.positions);
  std::cout << "[ ik       ] MPJPE to clean: noisy input " << 1e3 * mpjpe_noisy
            << " mm, analytic " << 1e3 * mpjpe_analytic << " mm, ceres "
            << 1e3 * mpjpe_ceres << " mm (" << ceres.iterations
            << " iterations, fit MPJPE " << 1e3 * ceres.mpjpe
            << " mm); jitter: clean " << 1e3 * MeanAcceleration(clean)
            << " analytic " << 1e3 * jitter_analytic << " ceres "
            << 1e3 * jitter_ceres << " mm/frame^2" << std::endl;
  EXPECT_LT(mpjpe_ceres, mpjpe_noisy);
  EXPECT_LT(jitter_ceres, jitter_analytic);
  // Bone lengths are the target's in every frame.
  const RowMatrixXd lengths = BoneLengths(ceres.positions);
  for (Eigen::Index t = 0; t < lengths.rows(); ++t) {
    for (int j = 1; j < kNumJoints; ++j) {
      ASSERT_NEAR(lengths(t, j), motion::kTargetBoneLengths[j], 1e-9)
          << "frame " << t << " joint " << j;
    }
  }
  EXPECT_EQ(ceres.features.rows(), clean.rows() - 1);
  EXPECT_GT(ceres.iterations, 0);
  EXPECT_LE(ceres.iterations, IkOptions().max_iterations);
}

TEST(FitMotion, RobustLossesFit) {
  const RowMatrixXd clean = CleanMotion().topRows(60);
  const RowMatrixXd noisy = Corrupt(clean, 0.01, 0.05, 3);
  for (const char* loss : {"huber", "cauchy"}) {
    IkOptions options;
    options.loss = loss;
    const IkFit fit = FitMotion(noisy, options, "noisy");
    EXPECT_LT(Mpjpe(fit.positions, clean), Mpjpe(noisy, clean)) << loss;
  }
}

TEST(FitMotion, CeresKeepsExactSolution) {
  const RowMatrixXd clean = CleanMotion().topRows(40);
  const IkFit fit = FitMotion(clean, IkOptions(), "clean");
  // The smoothness terms pull a fast motion (the start of a tennis serve)
  // off the exact solution by a few millimetres (2.8 mm measured).
  EXPECT_LT(fit.mpjpe, 5e-3);
}

TEST(FitMotion, RejectsNaN) {
  RowMatrixXd joints = CleanMotion().topRows(10);
  joints(3, 3 * 5 + 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    FitMotion(joints, IkOptions(), "in.npy");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "in.npy");
    EXPECT_EQ(e.field(), "joints");
    EXPECT_NE(std::string(e.what()).find("frame 3, joint 5 (right_knee)"),
              std::string::npos)
        << e.what();
  }
}

TEST(FitMotion, RejectsWrongJointCount) {
  const RowMatrixXd joints = RowMatrixXd::Zero(10, 63);
  try {
    FitMotion(joints, IkOptions(), "in.npy");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "in.npy");
    EXPECT_NE(std::string(e.what()).find("[10, 63]"), std::string::npos)
        << e.what();
  }
}

TEST(FitMotion, RejectsSingleFrame) {
  const RowMatrixXd joints = CleanMotion().topRows(1);
  try {
    FitMotion(joints, IkOptions(), "in.npy");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "in.npy");
    EXPECT_NE(std::string(e.what()).find("at least 2 frames, got 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(FitMotion, TwoFramesWork) {
  const IkFit fit = FitMotion(CleanMotion().topRows(2), IkOptions(), "two");
  EXPECT_EQ(fit.features.rows(), 1);
}

TEST(FitMotions, SameBitsForOneAndTwoThreads) {
  const RowMatrixXd clean = CleanMotion();
  std::vector<RowMatrixXd> motions;
  for (int i = 0; i < 4; ++i) {
    motions.push_back(Corrupt(clean.topRows(30 + 10 * i), 0.01, 0.05, i));
  }
  const std::vector<IkFit> one = FitMotions(motions, IkOptions(), 1);
  const std::vector<IkFit> two = FitMotions(motions, IkOptions(), 2);
  ASSERT_EQ(one.size(), motions.size());
  ASSERT_EQ(two.size(), motions.size());
  for (size_t i = 0; i < motions.size(); ++i) {
    EXPECT_EQ(one[i].iterations, two[i].iterations);
    EXPECT_EQ(one[i].mpjpe, two[i].mpjpe);
    EXPECT_TRUE(one[i].motion.local_rotations == two[i].motion.local_rotations);
    EXPECT_TRUE(one[i].positions == two[i].positions);
    EXPECT_TRUE(one[i].features == two[i].features);
  }
}

TEST(FitMotions, RethrowsFirstBadMotion) {
  std::vector<RowMatrixXd> motions = {CleanMotion().topRows(5),
                                      RowMatrixXd::Zero(1, 66),
                                      RowMatrixXd::Zero(3, 60)};
  try {
    FitMotions(motions, IkOptions(), 2, {"a", "b", "c"});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "b");
  }
}

}  // namespace
}  // namespace comand::ik
