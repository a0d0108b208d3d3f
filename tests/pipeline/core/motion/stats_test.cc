#include "pipeline/core/motion/stats.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/npy_io.h"
#include "tests/pipeline/core/motion/golden_util.h"
#include "tests/testing/test_util.h"

namespace comand::motion {
namespace {

using testing::LoadSampleF32;
using testing::SamplePath;

std::string SampleDir() { return SamplePath(""); }

TEST(ComputeMeanStd, HandComputedPopulationStdAndGroupMeans) {
  // Three frames over two clips; dim 0: 0, 1, 2; dim 1: 0, 0, 0; dim 2: 0,
  // 3, 6.
  RowMatrixXf a = RowMatrixXf::Zero(2, kFeatureDim);
  RowMatrixXf b = RowMatrixXf::Zero(1, kFeatureDim);
  a(1, 0) = 1.0f;
  b(0, 0) = 2.0f;
  a(1, 2) = 3.0f;
  b(0, 2) = 6.0f;
  a.col(100).setConstant(5.0f);
  b(0, 100) = 5.0f;
  RowMatrixXf bad = RowMatrixXf::Zero(4, kFeatureDim);
  bad(2, 7) = std::numeric_limits<float>::quiet_NaN();
  MeanStdSummary summary;
  const MeanStd s = ComputeMeanStd({a, bad, b}, &summary);
  EXPECT_EQ(summary.num_clips, 2);
  EXPECT_EQ(summary.num_frames, 3);
  ASSERT_EQ(summary.skipped, std::vector<int64_t>{1});
  EXPECT_FLOAT_EQ(s.mean[0], 1.0f);
  EXPECT_FLOAT_EQ(s.mean[2], 3.0f);
  EXPECT_FLOAT_EQ(s.mean[100], 5.0f);
  EXPECT_FLOAT_EQ(s.std[0], std::sqrt(2.0f / 3.0f));  // ddof 0
  // Group dims 1–2: std 0 and sqrt(6) → both sqrt(6) / 2.
  EXPECT_FLOAT_EQ(s.std[1], std::sqrt(6.0f) / 2.0f);
  EXPECT_FLOAT_EQ(s.std[2], std::sqrt(6.0f) / 2.0f);
  EXPECT_EQ(s.std[3], 0.0f);
}

TEST(ComputeMeanStd, StdIsConstantPerGroupOnRealFeatures) {
  const RowMatrixXf f = LoadSampleF32("new_joint_vecs/012314.npy");
  const MeanStd s = ComputeMeanStd({f.topRows(100), f.bottomRows(70)});
  const Eigen::VectorXd mean = f.cast<double>().colwise().mean().transpose();
  EXPECT_LT((s.mean.cast<double>() - mean).cwiseAbs().maxCoeff(), 1e-6);
  for (const FeatureGroup& g : kFeatureGroups) {
    const Eigen::VectorXf seg = s.std.segment(g.begin, g.end - g.begin);
    EXPECT_EQ(seg.maxCoeff(), seg.minCoeff()) << g.name;
  }
  // The group value is the mean of the per-dim population stds.
  const RowMatrixXd centered = f.cast<double>().rowwise() - mean.transpose();
  const Eigen::VectorXd per_dim =
      (centered.array().square().colwise().mean()).sqrt().matrix().transpose();
  EXPECT_NEAR(s.std[kRicBegin], per_dim.segment(kRicBegin, 63).mean(), 1e-6);
}

TEST(MeanStdAccumulator, StreamingMatchesInMemoryAndGrouping) {
  const RowMatrixXf f = LoadSampleF32("new_joint_vecs/012314.npy");
  MeanStdAccumulator accumulator;
  for (Eigen::Index t = 0; t < f.rows(); t += 17) {
    EXPECT_TRUE(accumulator.Add(
        f.middleRows(t, std::min<Eigen::Index>(17, f.rows() - t))));
  }
  RowMatrixXf nan = f.topRows(3);
  nan(1, 200) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(accumulator.Add(nan));
  const MeanStd streamed = accumulator.Finish();
  EXPECT_EQ(accumulator.summary().num_frames, 170);
  EXPECT_EQ(accumulator.summary().skipped, std::vector<int64_t>{10});
  const MeanStd whole = ComputeMeanStd({f});
  EXPECT_LT((streamed.mean - whole.mean).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((streamed.std - whole.std).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(ComputeMeanStd, ThrowsWhenNothingIsUsableOrWidthIsWrong) {
  RowMatrixXf nan = RowMatrixXf::Constant(
      3, kFeatureDim, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(ComputeMeanStd({nan}, nullptr, "new_joint_vecs"), InputError);
  EXPECT_THROW(ComputeMeanStd({}), InputError);
  try {
    ComputeMeanStd({RowMatrixXf::Zero(2, 251)}, nullptr, "new_joint_vecs");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "new_joint_vecs: features: clip 0: expected shape [T, 263], "
                 "got [2, 251]");
  }
}

TEST(LoadMeanStd, ReadsSampleStatistics) {
  const MeanStd s = LoadMeanStd(SampleDir());
  ASSERT_EQ(s.mean.size(), kFeatureDim);
  // §10 table: constant Std per group.
  EXPECT_FLOAT_EQ(s.std[0], 0.0128255645f);
  EXPECT_FLOAT_EQ(s.std[2], 0.016927103f);
  EXPECT_FLOAT_EQ(s.std[3], 0.15376593f);
  EXPECT_FLOAT_EQ(s.std[40], 0.12224359f);
  EXPECT_FLOAT_EQ(s.std[100], 0.2996918f);
  EXPECT_FLOAT_EQ(s.std[200], 0.019470312f);
  EXPECT_FLOAT_EQ(s.std[262], 0.35593265f);
  EXPECT_FLOAT_EQ(s.mean[3], 0.9385506f);
  EXPECT_FLOAT_EQ(s.mean[259], 0.84805804f);
}

TEST(LoadEvaluatorMeanStd, ReadsFloat64Statistics) {
  const EvaluatorMeanStd e = LoadEvaluatorMeanStd(SampleDir());
  ASSERT_EQ(e.std.size(), kFeatureDim);
  EXPECT_NEAR(e.std[0], 0.000514673, 1e-9);
  EXPECT_NEAR(e.std[100], 0.300386488, 1e-9);
  EXPECT_NEAR(e.mean[3], 0.9175, 1e-4);
}

TEST(LoadMeanStd, RejectsWrongShapeAndZeroStd) {
  const std::string dir = comand::testing::TestDir();
  const std::vector<float> short_mean(262, 0.0f);
  WriteNpyF32(dir + "/Mean.npy", {262}, short_mean.data());
  try {
    LoadMeanStd(dir);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/Mean.npy: expected shape [263], got [262]");
  }
  const std::vector<float> mean(263, 0.0f);
  std::vector<float> std(263, 1.0f);
  std[17] = 0.0f;
  WriteNpyF32(dir + "/Mean.npy", {263}, mean.data());
  WriteNpyF32(dir + "/Std.npy", {263}, std.data());
  try {
    LoadMeanStd(dir);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/Std.npy: expected every std > 0, got 0 at dim 17");
  }
}

TEST(Normalize, RoundTripAndEvaluatorMapping) {
  const MeanStd s = LoadMeanStd(SampleDir());
  const EvaluatorMeanStd e = LoadEvaluatorMeanStd(SampleDir());
  const RowMatrixXf f = LoadSampleF32("new_joint_vecs/012314.npy").topRows(20);
  const RowMatrixXf x = Normalize(f, s);
  EXPECT_NEAR(x(3, 5), (f(3, 5) - s.mean[5]) / s.std[5], 1e-6);
  EXPECT_LT((Denormalize(x, s) - f).cwiseAbs().maxCoeff(), 1e-6);
  const RowMatrixXf ev = NormalizedToEvaluator(x, s, e);
  const double expected =
      (x(7, 3) * double(s.std[3]) + s.mean[3] - e.mean[3]) / e.std[3];
  EXPECT_NEAR(ev(7, 3), expected, 1e-5);
  // Equivalent to normalising the raw features with the evaluator stats.
  EXPECT_LT((FeaturesToEvaluator(f, e) - ev).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace comand::motion
