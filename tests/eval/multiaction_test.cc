#include "eval/multiaction.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::eval {
namespace {

// Cluster 0: 3 of 4 members label 5; cluster 1: 2 of 4 label 5, 2 label 6;
// cluster 2: 1 of 3 label 7 (below the share); cluster 3: one member.
TEST(DominantActions, OneClusterPerLabelAboveTheShare) {
  const std::vector<int32_t> assignment = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 3};
  const std::vector<int32_t> label = {5, 5, 5, -1, 5, 5, 6, 6, 7, -1, -1, 8};
  const std::vector<ActionChoice> a =
      DominantActions(assignment, label, 4, 0.5);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].cluster, 0);  // label 5: 0.75 beats cluster 1's 0.5
  EXPECT_EQ(a[0].label, 5);
  EXPECT_DOUBLE_EQ(a[0].share, 0.75);
  EXPECT_EQ(a[0].size, 4);
  EXPECT_EQ(a[1].cluster, 1);  // label 6 at exactly the share
  EXPECT_EQ(a[1].label, 6);
  // Label 8's single-member cluster is below min_size 2.
  EXPECT_EQ(DominantActions(assignment, label, 4, 0.5, 1).size(), 3u);
  EXPECT_THROW(DominantActions({0, 4}, {1, 1}, 4, 0.5), InputError);
}

TEST(DominantActions, TiesGoToTheLowerCluster) {
  const std::vector<ActionChoice> a =
      DominantActions({1, 1, 0, 0}, {3, 3, 3, 3}, 2, 0.5);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].cluster, 0);
}

TEST(DrawCombinations, DistinctSeededAndCoveringEveryAction) {
  const auto a = DrawCombinations(5, 3, 200, 11);
  const auto b = DrawCombinations(5, 3, 200, 11);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, DrawCombinations(5, 3, 200, 12));
  std::vector<int> first(5, 0);
  for (const auto& seq : a) {
    ASSERT_EQ(seq.size(), 3u);
    EXPECT_EQ(std::set<int>(seq.begin(), seq.end()).size(), 3u);
    for (int x : seq) ASSERT_TRUE(x >= 0 && x < 5);
    ++first[seq[0]];
  }
  for (int c : first) EXPECT_NEAR(c / 200.0, 0.2, 0.08);  // uniform first
  EXPECT_THROW(DrawCombinations(2, 3, 1, 0), InputError);
}

RowMatrixXf Joints(int frames) { return RowMatrixXf::Zero(frames, 66); }

TEST(JerkAroundBoundaries, CubicMotionHasConstantJerk) {
  // x(t) = a·t³ (t in s) for every joint: jerk 6a everywhere.
  const double fps = 20, a = 0.5;
  RowMatrixXf p = Joints(60);
  for (int t = 0; t < 60; ++t)
    for (int j = 0; j < 22; ++j) p(t, 3 * j) = a * std::pow(t / fps, 3);
  const JerkSplit s = JerkAroundBoundaries(p, {30}, fps, 5);
  EXPECT_NEAR(s.within, 6 * a, 1e-3);
  EXPECT_NEAR(s.transition, 6 * a, 1e-3);
  EXPECT_NEAR(s.ratio, 1.0, 1e-3);
}

TEST(JerkAroundBoundaries, AJumpAtTheBoundaryIsATransitionSpike) {
  // Constant velocity (zero jerk) plus a 0.1 m step at frame 30 and a
  // little within-segment wobble so the ratio is finite.
  RowMatrixXf p = Joints(60);
  for (int t = 0; t < 60; ++t) {
    p(t, 0) = 0.05f * t + (t >= 30 ? 0.1f : 0.0f);
    p(t, 4) = 0.001f * static_cast<float>(t % 2);
  }
  const JerkSplit s = JerkAroundBoundaries(p, {30}, 20, 5);
  EXPECT_GT(s.transition, 10 * s.within);
  EXPECT_GT(s.ratio, 10);
  EXPECT_THROW(JerkAroundBoundaries(Joints(3), {}, 20, 5), InputError);
}

TEST(FootSkating, SlidingFeetOnTheFloorAndLiftedFeet) {
  RowMatrixXf p = Joints(21);
  for (int t = 0; t < 21; ++t) {
    for (int j : {7, 8, 10, 11}) {
      p(t, 3 * j) = 0.05f * t;  // 1 m/s at 20 fps
      p(t, 3 * j + 1) = 0.01f;
    }
  }
  FootSkate f = FootSkating(p, 20);
  EXPECT_NEAR(f.speed, 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(f.contact_share, 1.0);
  // Lift the ankles: only the feet count, still sliding at 1 m/s.
  for (int t = 0; t < 21; ++t) p(t, 3 * 7 + 1) = p(t, 3 * 8 + 1) = 0.2f;
  f = FootSkating(p, 20);
  EXPECT_NEAR(f.speed, 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(f.contact_share, 0.5);
  // A joint that crosses 5 cm between two frames is not in contact.
  p(10, 3 * 10 + 1) = 0.06f;
  EXPECT_LT(FootSkating(p, 20).contact_share, 0.5);
  EXPECT_THROW(FootSkating(RowMatrixXf::Zero(4, 63), 20), InputError);
}

TEST(CrossFadeConcat, LinearRampAroundEachBoundary) {
  // Segments of 6 frames, fade 4: clip i is 10 rows of value i.
  std::vector<RowMatrixXf> clips;
  for (int i = 0; i < 3; ++i)
    clips.push_back(RowMatrixXf::Constant(10, 2, static_cast<float>(i)));
  clips[1](2, 0) = 42.0f;  // segment 1's first own row (u = 0, row F/2)
  const RowMatrixXf out = CrossFadeConcat(clips, 6, 4);
  ASSERT_EQ(out.rows(), 18);
  EXPECT_FLOAT_EQ(out(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(out(3, 1), 0.0f);
  // Boundary 6: t = 4..7, w = (t - 4 + 0.5) / 4.
  EXPECT_FLOAT_EQ(out(4, 1), 0.125f);
  EXPECT_FLOAT_EQ(out(5, 1), 0.375f);
  EXPECT_FLOAT_EQ(out(6, 1), 0.625f);
  EXPECT_FLOAT_EQ(out(7, 1), 0.875f);
  // Row 6 blends clip 0 row 8 and clip 1 row 2 (= 42 in column 0).
  EXPECT_FLOAT_EQ(out(6, 0), 0.625f * 42.0f);
  EXPECT_FLOAT_EQ(out(8, 1), 1.0f);
  // Boundary 12: t = 11 has w = 0.375 between values 1 and 2.
  EXPECT_FLOAT_EQ(out(11, 1), 1.375f);
  EXPECT_FLOAT_EQ(out(17, 1), 2.0f);
  EXPECT_THROW(CrossFadeConcat(clips, 6, 3), InputError);
  clips[2] = RowMatrixXf::Zero(9, 2);
  EXPECT_THROW(CrossFadeConcat(clips, 6, 4), InputError);
}

}  // namespace
}  // namespace comand::eval
