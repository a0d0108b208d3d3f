#include "pipeline/core/mocap/resample.h"

#include <gtest/gtest.h>

namespace comand::mocap {
namespace {

// [n, 2] frames: row i = (i, 10 i²), so linear interpolation is visible.
RowMatrixXd Ramp(int n) {
  RowMatrixXd frames(n, 2);
  for (int i = 0; i < n; ++i) frames.row(i) << i, 10.0 * i * i;
  return frames;
}

TEST(FpsFromFrameTime, SnapsRoundedFrameTimes) {
  EXPECT_EQ(FpsFromFrameTime(0.0333333), 30.0);
  EXPECT_EQ(FpsFromFrameTime(0.05), 20.0);
  EXPECT_EQ(FpsFromFrameTime(0.00833333), 120.0);
  EXPECT_NEAR(FpsFromFrameTime(1.0 / 29.97), 29.97, 1e-9);
}

TEST(ResampledFrameCount, Nominal) {
  EXPECT_EQ(ResampledFrameCount(195, 30, 20), 130);
  EXPECT_EQ(ResampledFrameCount(196, 30, 20),
            131);  // (N−1)·2/3 whole: k = 130 lands on 195
  EXPECT_EQ(ResampledFrameCount(20, 30, 20), 13);
  EXPECT_EQ(ResampledFrameCount(1901, 30, 20), 1267);
  EXPECT_EQ(ResampledFrameCount(1, 30, 20), 1);
  EXPECT_EQ(ResampledFrameCount(101, 20, 20), 101);
  EXPECT_EQ(ResampledFrameCount(121, 120, 20), 21);
  EXPECT_EQ(ResampledFrameCount(26, 25, 20), 21);
  EXPECT_EQ(ResampledFrameCount(11, 10, 20), 21);  // upsampling
}

TEST(ResampleLinear, ThirtyToTwenty) {
  const RowMatrixXd in = Ramp(195);
  const RowMatrixXd out = ResampleLinear(in, 30, 20);
  ASSERT_EQ(out.rows(), 130);
  ASSERT_EQ(out.cols(), 2);
  for (int k = 0; k < out.rows(); ++k) {
    const double s = 1.5 * k;
    EXPECT_DOUBLE_EQ(out(k, 0), s);
    if (k % 2 == 0) {
      // Even k coincide with source frame 1.5 k: copied exactly.
      EXPECT_EQ(out.row(k), in.row(3 * k / 2));
    } else {
      EXPECT_DOUBLE_EQ(out(k, 1),
                       0.5 * (in(3 * k / 2, 1) + in(3 * k / 2 + 1, 1)));
    }
  }
}

TEST(ResampleLinear, GeneralRates) {
  const RowMatrixXd in = Ramp(26);
  const RowMatrixXd out = ResampleLinear(in, 25, 20);  // s = 1.25 k
  ASSERT_EQ(out.rows(), 21);
  EXPECT_DOUBLE_EQ(out(1, 1), 0.75 * in(1, 1) + 0.25 * in(2, 1));
  EXPECT_EQ(out.row(4), in.row(5));
  EXPECT_EQ(out.row(20), in.row(25));
  const RowMatrixXd same = ResampleLinear(in, 20, 20);
  EXPECT_EQ(same, in);
  const RowMatrixXd one = ResampleLinear(Ramp(1), 30, 20);
  EXPECT_EQ(one, Ramp(1));
}

}  // namespace
}  // namespace comand::mocap
