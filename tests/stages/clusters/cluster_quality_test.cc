#include "stages/clusters/cluster_quality.h"

#include <cmath>

#include <gtest/gtest.h>

#include "stages/kmeans/label_metrics.h"

namespace comand::clusters {
namespace {

TEST(ScoreWindows, ScoresOnlyTheKeptWindows) {
  // Windows 0-3 agree perfectly with the truth; windows 4-7 disagree.
  const std::vector<int32_t> a = {0, 0, 1, 1, 0, 1, 0, 1};
  const std::vector<int32_t> t = {5, 5, 6, 6, 6, 5, 5, 6};
  const std::vector<uint8_t> first = {1, 1, 1, 1, 0, 0, 0, 0};
  const Scores kept = ScoreWindows(a, t, first);
  EXPECT_DOUBLE_EQ(kept.nmi, 1.0);
  EXPECT_DOUBLE_EQ(kept.ari, 1.0);
  EXPECT_DOUBLE_EQ(kept.purity, 1.0);
  const Scores all = ScoreWindows(a, t, {});
  EXPECT_DOUBLE_EQ(all.nmi, NormalizedMutualInfo(a, t));
  EXPECT_LT(all.nmi, 0.5);
  // No labelled window: NaN, written as null.
  const Scores none = ScoreWindows(a, std::vector<int32_t>(8, -1), {});
  EXPECT_TRUE(std::isnan(none.nmi));
  EXPECT_TRUE(ScoresJson(none)["nmi"].is_null());
}

TEST(DominantLabels, MajorityOfInliersTiesToTheLowestLabel) {
  const std::vector<int32_t> a = {0, 0, 0, 0, 1, 1, 1, 1, 2};
  const std::vector<int32_t> l = {3, 3, 4, 4, 2, 2, 1, 4, -1};
  // Window 3 is an outlier: cluster 0 becomes 3, 3, 4 (share 2/3).
  const std::vector<uint8_t> inlier = {1, 1, 1, 0, 1, 1, 1, 1, 1};
  const std::vector<DominantLabel> d = DominantLabels(a, l, inlier, 4);
  EXPECT_EQ(d[0].label, 3);
  EXPECT_EQ(d[0].inliers, 3);
  EXPECT_DOUBLE_EQ(d[0].share, 2.0 / 3.0);
  EXPECT_FALSE(d[0].mixed);
  EXPECT_EQ(d[1].label, 2);
  EXPECT_DOUBLE_EQ(d[1].share, 0.5);
  EXPECT_FALSE(d[1].mixed);    // 50% is not under half
  EXPECT_EQ(d[2].label, -1);   // unlabelled
  EXPECT_EQ(d[3].inliers, 0);  // empty
  EXPECT_TRUE(std::isnan(d[3].share));
  // With every window: cluster 0 ties 3 and 4 at 2 each -> 3, mixed? no.
  const std::vector<DominantLabel> all = DominantLabels(a, l, {}, 4);
  EXPECT_EQ(all[0].label, 3);
  EXPECT_DOUBLE_EQ(all[0].share, 0.5);
}

TEST(DominantLabels, UnderHalfIsMixed) {
  const std::vector<DominantLabel> d =
      DominantLabels({0, 0, 0, 0, 0}, {1, 1, 2, 3, 4}, {}, 1);
  EXPECT_EQ(d[0].label, 1);
  EXPECT_DOUBLE_EQ(d[0].share, 0.4);
  EXPECT_TRUE(d[0].mixed);
}

TEST(NameVerb, FirstWordWithoutTheDuplicateSuffix) {
  EXPECT_EQ(NameVerb("walk"), "walk");
  EXPECT_EQ(NameVerb("walk-2"), "walk");
  EXPECT_EQ(NameVerb("wave right hand-3"), "wave");
  EXPECT_EQ(NameVerb("Kick left leg"), "kick");
  EXPECT_EQ(NameVerb("jumping-jack"), "jumping-jack");  // not a number
  EXPECT_EQ(LabelHeadWord("jumping_jack"), "jumping");
  EXPECT_EQ(LabelHeadWord("walk-turn-left"), "walk");
  EXPECT_EQ(LabelHeadWord("kick_left"), "kick");
}

TEST(SameLemma, RegularInflections) {
  EXPECT_TRUE(SameLemma("walk", "walk"));
  EXPECT_TRUE(SameLemma("jump", "jumping"));
  EXPECT_TRUE(SameLemma("jumping", "jump"));
  EXPECT_TRUE(SameLemma("wave", "waving"));
  EXPECT_TRUE(SameLemma("wave", "waves"));
  EXPECT_TRUE(SameLemma("run", "running"));
  EXPECT_TRUE(SameLemma("sit", "sitting"));
  EXPECT_TRUE(SameLemma("carry", "carries"));
  EXPECT_TRUE(SameLemma("raise", "raised"));
  EXPECT_FALSE(SameLemma("walk", "wave"));
  EXPECT_FALSE(SameLemma("run", "rung"));
  EXPECT_FALSE(SameLemma("box", "punch"));
}

TEST(ScoreNames, ShareOfClustersNamedWithTheirLabelsVerb) {
  const NameQuality q =
      ScoreNames({"walk", "walk-2", "wave right hand", "box air", "empty"},
                 {"walk", "walking", "raise", "punch", ""});
  EXPECT_EQ(q.with_verb, 4);
  EXPECT_EQ(q.matched, 2);
  EXPECT_DOUBLE_EQ(q.share, 0.5);
  EXPECT_TRUE(std::isnan(ScoreNames({"walk"}, {""}).share));
}

TEST(DominantVerbs, VerbLabelElseTheLabelsHeadWord) {
  const std::vector<int32_t> a = {0, 0, 0, 1, 1};
  const std::vector<int32_t> content = {0, 0, 1, 1, 1};
  const std::vector<int32_t> verb = {1, 1, 0, -1, -1};
  const std::vector<DominantLabel> d = DominantLabels(a, content, {}, 2);
  const std::vector<std::string> v = DominantVerbs(
      a, content, verb, {}, d, {"wave-left-hand", "sit_down"}, {"bow", "wave"});
  EXPECT_EQ(v[0], "wave");  // the verb label of the dominant content
  EXPECT_EQ(v[1], "sit");   // no verb label: the content's head word
}

}  // namespace
}  // namespace comand::clusters
