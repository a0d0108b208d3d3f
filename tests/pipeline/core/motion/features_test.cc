#include "pipeline/core/motion/features.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_layout.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::ExpectMaxError;
using testing::LoadSampleF32;
using testing::LoadSampleF64;
using testing::MaxAbsDiff;

// Compares every feature group with the golden README's tolerances; contacts
// must be identical.
void ExpectFeaturesMatch(const std::string& name,
                         const RowMatrixXf& ours,
                         const RowMatrixXf& golden) {
  ASSERT_EQ(ours.rows(), golden.rows());
  ASSERT_EQ(ours.cols(), kFeatureDim);
  ASSERT_EQ(golden.cols(), kFeatureDim);
  ExpectMaxError(name + "_dim0", MaxAbsDiff(ours, golden, 0, 1), 1e-5);
  ExpectMaxError(name + "_dims1to3", MaxAbsDiff(ours, golden, 1, 4), 1e-5);
  ExpectMaxError(
      name + "_ric", MaxAbsDiff(ours, golden, kRicBegin, kRot6dBegin), 2e-5);
  ExpectMaxError(name + "_rot6d",
                 MaxAbsDiff(ours, golden, kRot6dBegin, kLocalVelBegin),
                 5e-5);
  ExpectMaxError(name + "_localvel",
                 MaxAbsDiff(ours, golden, kLocalVelBegin, kContactBegin),
                 2e-5);
  EXPECT_EQ(MaxAbsDiff(ours, golden, kContactBegin, kFeatureDim), 0.0)
      << name << " contacts";
}

// Golden (b): process_file on new_joints/012314 widened to float64.
class GoldenB : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    input_ =
        new RowMatrixXd(LoadSampleF32("new_joints/012314.npy").cast<double>());
    extras_ = new FeatureExtras;
    features_ = new RowMatrixXf(ExtractFeatures(*input_, {}, extras_));
  }
  static void TearDownTestSuite() {
    delete input_;
    delete extras_;
    delete features_;
  }
  static RowMatrixXd* input_;
  static FeatureExtras* extras_;
  static RowMatrixXf* features_;
};
RowMatrixXd* GoldenB::input_ = nullptr;
FeatureExtras* GoldenB::extras_ = nullptr;
RowMatrixXf* GoldenB::features_ = nullptr;

TEST_F(GoldenB, Nominal) {
  ASSERT_EQ(input_->rows(), 170);
  ASSERT_EQ(features_->rows(), 169);
  ExpectFeaturesMatch("b", *features_, LoadSampleF32("golden/b_features.npy"));
}

TEST_F(GoldenB, GlobalAndLocalPositions) {
  ExpectMaxError("b_global_positions",
                 MaxAbsDiff(extras_->global_positions,
                            LoadSampleF32("golden/b_global_positions.npy")),
                 1e-5);
  ExpectMaxError("b_local_positions",
                 MaxAbsDiff(extras_->local_positions,
                            LoadSampleF32("golden/b_local_positions.npy")),
                 2e-5);
}

TEST_F(GoldenB, UniformSkeletonStep) {
  ExpectMaxError(
      "b_step1_uniform_skeleton",
      MaxAbsDiff(extras_->uniform_skeleton,
                 LoadSampleF64("golden/b_step1_uniform_skeleton.npy")),
      1e-5);
}

TEST_F(GoldenB, SmoothedIkForward) {
  const RowMatrixXd golden = LoadSampleF64("golden/b_ik_forward_smoothed.npy");
  ExpectMaxError("b_ik_forward_smoothed",
                 MaxAbsDiff(extras_->forward_smoothed, golden),
                 1e-5);
}

TEST_F(GoldenB, SmoothedIkQuaternions) {
  const RowMatrixXf golden = LoadSampleF32("golden/b_ik_quat_smoothed.npy");
  ASSERT_EQ(golden.cols(), 4 * kNumJoints);
  ExpectMaxError(
      "b_ik_quat_root", MaxAbsDiff(extras_->quaternions, golden, 0, 4), 1e-5);
  ExpectMaxError("b_ik_quat_joints",
                 MaxAbsDiff(extras_->quaternions, golden, 4, 4 * kNumJoints),
                 5e-5);
  // r[0] is forced to the identity (quirk Q2).
  EXPECT_EQ(extras_->quaternions(0, 0), 1.0f);
  EXPECT_EQ(extras_->quaternions(0, 2), 0.0f);
}

TEST_F(GoldenB, ReferenceScalars) {
  // golden/README.md "Reference scalars for (b)".
  EXPECT_NEAR(extras_->scale, 1.0000004f, 2e-7);
  EXPECT_NEAR(extras_->floor_height, 2.8e-7, 5e-8);
  EXPECT_NEAR(extras_->facing[0], 1.0f, 1e-6);
  EXPECT_NEAR(extras_->facing[2], 0.0f, 1e-6);
  const float expected[8] = {0.10637320f,
                             -0.0020943047f,
                             0.0016202820f,
                             0.83699930f,
                             0.08057925f,
                             0.77306348f,
                             0.0065907133f,
                             -0.032647245f};
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR((*features_)(0, i), expected[i], 1e-6) << "F[0, " << i << "]";
  const double sums[4] = {134, 137, 126, 126};
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(features_->col(kContactBegin + k).cast<double>().sum(), sums[k]);
}

TEST_F(GoldenB, InvariantToScaleRotationAndTranslation) {
  // Golden (c) = R_y(37°)·(1.1·x_b) + (1.5, 0.25, −0.75): canonicalisation
  // undoes it, so (c) matches both its golden and b's features.
  const RowMatrixXd input_c = LoadSampleF64("golden/c_input_perturbed.npy");
  FeatureExtras extras_c;
  const RowMatrixXf features_c = ExtractFeatures(input_c, {}, &extras_c);
  ExpectFeaturesMatch("c", features_c, LoadSampleF32("golden/c_features.npy"));
  ExpectMaxError("c_global_positions",
                 MaxAbsDiff(extras_c.global_positions,
                            LoadSampleF32("golden/c_global_positions.npy")),
                 1e-5);
  ExpectMaxError("c_vs_b_ric",
                 MaxAbsDiff(features_c, *features_, kRicBegin, kRot6dBegin),
                 2e-5);
  ExpectMaxError(
      "c_vs_b_rot6d",
      MaxAbsDiff(features_c, *features_, kRot6dBegin, kLocalVelBegin),
      5e-5);
  ExpectMaxError(
      "c_vs_b_root", MaxAbsDiff(features_c, *features_, 0, kRicBegin), 1e-5);
  ExpectMaxError(
      "c_vs_b_localvel",
      MaxAbsDiff(features_c, *features_, kLocalVelBegin, kContactBegin),
      2e-5);
  EXPECT_EQ(MaxAbsDiff(features_c, *features_, kContactBegin, kFeatureDim),
            0.0);
}

TEST(ExtractFeatures, SpinningStatueReproducesHeadingWrapQuirk) {
  // Golden (e): a body turning left 4°/frame for 396°.
  FeatureExtras extras;
  const RowMatrixXf f =
      ExtractFeatures(LoadSampleF64("golden/e_input_spin.npy"), {}, &extras);
  ExpectFeaturesMatch("e", f, LoadSampleF32("golden/e_features.npy"));
  ExpectMaxError("e_global_positions",
                 MaxAbsDiff(extras.global_positions,
                            LoadSampleF32("golden/e_global_positions.npy")),
                 1e-5);
  // Quirk Q4: only row 44 has a positive root rotation velocity.
  ASSERT_EQ(f.rows(), 99);
  EXPECT_GT(f(44, 0), 0.0f);
  EXPECT_NEAR(f(44, 0), 0.0363512f, 1e-5);
  EXPECT_NEAR(f(0, 0), -0.2453846f, 1e-5);  // quirk Q2
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    if (t != 44) {
      EXPECT_LT(f(t, 0), 0.0f) << "row " << t;
    }
  }
}

TEST(ExtractFeatures, MirroredInputMatchesGolden) {
  // Golden (f): the mirrored raw joints re-encoded (not a feature permutation,
  // Q7).
  const RowMatrixXf f =
      ExtractFeatures(LoadSampleF64("golden/f_input_mirrored.npy"));
  ExpectFeaturesMatch("f", f, LoadSampleF32("golden/f_features.npy"));
}

TEST(ExtractFeatures, RowMajorLayout) {
  // new_joints (170, 22, 3) viewed as [170, 66]: joint j of frame t is
  // row t, columns 3j..3j+2, and the buffer is row-major.
  const RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>();
  ASSERT_EQ(joints.rows(), 170);
  ASSERT_EQ(joints.cols(), 66);
  EXPECT_EQ(joints(0, 1), joints.data()[1]);
  EXPECT_EQ(joints(1, 0), joints.data()[66]);
  EXPECT_NE(joints(0, 1), joints(1, 0));
  const RowMatrixXf f = ExtractFeatures(joints.topRows(10));
  ASSERT_EQ(f.rows(), 9);
  ASSERT_EQ(f.cols(), 263);
  EXPECT_EQ(f(0, 1), f.data()[1]);
  EXPECT_EQ(f(1, 0), f.data()[263]);
  // Frame 0's RIC left hip equals G[0, 1] (r[0] = identity, root at origin).
  EXPECT_NEAR(f(0, RicIndex(kLeftHip)), 0.08057925f, 1e-6);
}

TEST(ExtractFeatures, TwoFramesGiveOneRow) {
  const RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>().topRows(2);
  const RowMatrixXf f = ExtractFeatures(joints);
  EXPECT_EQ(f.rows(), 1);
  EXPECT_TRUE(f.allFinite());
}

std::string ExpectInputError(const RowMatrixXd& joints,
                             const FeatureOptions& options) {
  try {
    ExtractFeatures(joints, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(ExtractFeatures, RejectsFewerThanTwoFrames) {
  FeatureOptions options;
  options.source = "clips/000001.npy";
  const RowMatrixXd one =
      LoadSampleF32("new_joints/012314.npy").cast<double>().topRows(1);
  EXPECT_EQ(ExpectInputError(one, options),
            "clips/000001.npy: joints: expected at least 2 frames (features "
            "need frame t+1), got 1");
  EXPECT_NE(ExpectInputError(RowMatrixXd(0, 66), options).find("got 0"),
            std::string::npos);
}

TEST(ExtractFeatures, RejectsNaNNamingTheSource) {
  FeatureOptions options;
  options.source = "joints/007975.npy";
  RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>().topRows(5);
  joints(3, 3 * kSpine1 + 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ExpectInputError(joints, options),
            "joints/007975.npy: joints: expected finite positions, got nan at "
            "frame 3, joint 3 (spine1), axis y");
  joints(3, 3 * kSpine1 + 1) = std::numeric_limits<double>::infinity();
  EXPECT_NE(ExpectInputError(joints, options).find("got inf"),
            std::string::npos);
}

TEST(ExtractFeatures, RejectsWrongWidth) {
  FeatureOptions options;
  options.source = "x.npy";
  EXPECT_EQ(
      ExpectInputError(RowMatrixXd::Zero(4, 156), options),
      "x.npy: joints: expected shape [T, 66] (22 joints × xyz), got [4, 156]");
}

TEST(FeatureOptions, DefaultsPassAndThresholdRejects) {
  FeatureOptions options;
  EXPECT_EQ(options.foot_threshold, 0.002);
  EXPECT_NO_THROW(options.Check());
  options.source = "configs/x.yaml";
  options.foot_threshold = 0.0;
  EXPECT_THROW(options.Check(), InputError);
  options.foot_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(options.Check(), InputError);
}

TEST(ExtractFeatures, FootThresholdControlsContacts) {
  const RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>();
  auto count_contacts = [&](double threshold) {
    FeatureOptions options;
    options.foot_threshold = threshold;
    return ExtractFeatures(joints, options).rightCols(4).sum();
  };
  EXPECT_EQ(count_contacts(1e3), 4.0f * 169);  // every displacement is below
  EXPECT_EQ(count_contacts(0.002), 134.0f + 137 + 126 + 126);
  EXPECT_LT(count_contacts(1e-6), count_contacts(0.002));
}

TEST(ExtractFeatures, ZeroLengthBoneGivesNaNLikeTheReference) {
  // Quirk Q6: no guard; the NaN reaches the features (stats skip such clips).
  RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>().topRows(4);
  joints.block(2, 3 * kHead, 1, 3) = joints.block(2, 3 * kNeck, 1, 3);
  const RowMatrixXf f = ExtractFeatures(joints);
  EXPECT_FALSE(f.allFinite());
}

TEST(RetargetToUniformSkeleton, GivesTargetBoneLengths) {
  const RowMatrixXd joints =
      1.3 * LoadSampleF64("golden/c_input_perturbed.npy");
  float scale = 0.0f;
  const RowMatrixXd n = RetargetToUniformSkeleton(joints, &scale);
  EXPECT_NEAR(scale, 1.0 / (1.1 * 1.3), 1e-6);
  for (Eigen::Index t = 0; t < n.rows(); t += 17) {
    for (int j = 1; j < kNumJoints; ++j) {
      const double len =
          (n.row(t).segment<3>(3 * j) - n.row(t).segment<3>(3 * kParents[j]))
              .norm();
      EXPECT_NEAR(len, kTargetBoneLengths[j], 1e-6)
          << "frame " << t << " joint " << j;
    }
  }
}

}  // namespace
}  // namespace comand::motion
