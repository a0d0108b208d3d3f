#include "pipeline/core/motion/gaussian_filter.h"

#include <numeric>

#include <gtest/gtest.h>

#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::ExpectMaxError;
using testing::LoadSampleF64;
using testing::MaxAbsDiff;

TEST(GaussianFilter1d, MatchesScipyNearest) {
  // d_quat: σ = 20, truncate 4 (161 taps) on 50 rows, so the border rule
  // matters everywhere.
  const RowMatrixXd in = LoadSampleF64("golden/d_quat/gauss_in.npy");
  const RowMatrixXd golden =
      LoadSampleF64("golden/d_quat/gauss_sigma20_nearest.npy");
  ASSERT_EQ(in.rows(), 50);
  const RowMatrixXd ours = GaussianFilter1d(in, 20.0, 4.0);
  ExpectMaxError("d_gauss_sigma20_nearest", MaxAbsDiff(ours, golden), 1e-12);
  EXPECT_EQ(ours.col(1).cwiseAbs().maxCoeff(), 0.0);
}

TEST(GaussianKernel1d, NormalisedAndSymmetric) {
  const std::vector<double> w = GaussianKernel1d(20.0, 80);
  ASSERT_EQ(w.size(), 161u);
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-15);
  for (int i = 0; i < 80; ++i) EXPECT_EQ(w[i], w[160 - i]);
  EXPECT_GT(w[80], w[79]);
}

TEST(GaussianFilter1d, ConstantStaysConstantAndSingleRowWorks) {
  const RowMatrixXd c = RowMatrixXd::Constant(7, 2, 0.25);
  EXPECT_LT((GaussianFilter1d(c, 20.0) - c).cwiseAbs().maxCoeff(), 1e-15);
  RowMatrixXd one(1, 3);
  one << 1.0, -2.0, 3.0;
  EXPECT_LT((GaussianFilter1d(one, 20.0) - one).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace comand::motion
