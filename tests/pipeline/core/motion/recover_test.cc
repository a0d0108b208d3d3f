#include "pipeline/core/motion/recover.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/features.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::ExpectMaxError;
using testing::LoadSampleF32;
using testing::MaxAbsDiff;

TEST(RecoverFromRic, OfficialFeaturesGiveOfficialJoints) {
  // Golden (a), and the dataset's own new_joints (§8.2 check).
  const RowMatrixXf features = LoadSampleF32("new_joint_vecs/012314.npy");
  const RowMatrixXf positions = RecoverFromRic(features);
  ASSERT_EQ(positions.rows(), 170);
  ASSERT_EQ(positions.cols(), 66);
  ExpectMaxError(
      "a_recover_from_ric",
      MaxAbsDiff(positions,
                 LoadSampleF32("golden/a_recover_from_ric_012314.npy")),
      1e-5);
  ExpectMaxError("a_recover_vs_new_joints",
                 MaxAbsDiff(positions, LoadSampleF32("new_joints/012314.npy")),
                 1e-5);
}

TEST(RecoverFromRic, GoldenBFeatures) {
  const RowMatrixXf positions =
      RecoverFromRic(LoadSampleF32("golden/b_features.npy"));
  ExpectMaxError(
      "b_recover_from_ric",
      MaxAbsDiff(positions, LoadSampleF32("golden/b_recover_from_ric.npy")),
      1e-5);
}

TEST(RecoverFromRic, GoldenEFeaturesKeepTheWrongHeading) {
  // After the Q4 sign flip at row 44 the reference reconstruction is off by
  // up to 7 cm; ours must be off the same way.
  const RowMatrixXf positions =
      RecoverFromRic(LoadSampleF32("golden/e_features.npy"));
  ExpectMaxError(
      "e_recover_from_ric",
      MaxAbsDiff(positions, LoadSampleF32("golden/e_recover_from_ric.npy")),
      1e-5);
  const RowMatrixXf g =
      LoadSampleF32("golden/e_global_positions.npy").topRows(99);
  EXPECT_LT(MaxAbsDiff(positions.topRows(45), g.topRows(45)), 1e-5);
  EXPECT_GT(MaxAbsDiff(positions, g), 0.05);
}

TEST(RecoverFromRic, RoundTripOfOurFeaturesGivesGlobalPositions) {
  const RowMatrixXd joints =
      LoadSampleF32("new_joints/012314.npy").cast<double>();
  FeatureExtras extras;
  const RowMatrixXf features = ExtractFeatures(joints, {}, &extras);
  const RowMatrixXf positions = RecoverFromRic(features);
  ExpectMaxError("b_roundtrip_ric_vs_g",
                 MaxAbsDiff(positions, extras.global_positions.topRows(169)),
                 1e-5);
}

TEST(RecoverRootRotPos, FrameZeroAndOne) {
  const RowMatrixXf features = LoadSampleF32("golden/b_features.npy");
  const RootTrajectory root = RecoverRootRotPos(features);
  ASSERT_EQ(root.rotations.rows(), 169);
  ASSERT_EQ(root.positions.cols(), 3);
  EXPECT_EQ(root.rotations(0, 0), 1.0f);
  EXPECT_EQ(root.positions(0, 0), 0.0f);
  EXPECT_EQ(root.positions(0, 2), 0.0f);
  EXPECT_EQ(root.positions(0, 1), features(0, kRootYDim));
  // §13: a[1] = F[0, 0]; the root xz of frame 1 is (−0.0023892, 0.0011415).
  EXPECT_NEAR(root.rotations(1, 2), std::sin(features(0, 0)), 1e-7);
  EXPECT_NEAR(root.positions(1, 0), -0.0023892f, 1e-6);
  EXPECT_NEAR(root.positions(1, 2), 0.0011415f, 1e-6);
}

TEST(RecoverFromRot, ReproducesGlobalPositions) {
  // §8.3: the rotation path with the target offsets reproduces G (~2e-6).
  const RowMatrixXf positions =
      RecoverFromRot(LoadSampleF32("golden/b_features.npy"));
  const RowMatrixXf g =
      LoadSampleF32("golden/b_global_positions.npy").topRows(169);
  ExpectMaxError("b_recover_from_rot_vs_g", MaxAbsDiff(positions, g), 1e-5);
}

TEST(RecoverFromRic, RejectsWrongWidth) {
  try {
    RecoverFromRic(RowMatrixXf::Zero(4, 5), "out/clips.h5");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "out/clips.h5: features: expected shape [T, 263], got [4, 5]");
  }
  EXPECT_THROW(RecoverFromRot(RowMatrixXf::Zero(2, 262)), InputError);
}

TEST(RecoverFromRic, EmptyInputGivesEmptyOutput) {
  const RowMatrixXf positions = RecoverFromRic(RowMatrixXf(0, kFeatureDim));
  EXPECT_EQ(positions.rows(), 0);
  EXPECT_EQ(positions.cols(), 66);
}

}  // namespace
}  // namespace comand::motion
