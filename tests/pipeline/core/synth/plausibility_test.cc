#include "pipeline/core/synth/plausibility.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/synth/synth.h"

namespace comand::synth {
namespace {

// ---- the measures on hand-made data ---------------------------------------

TEST(LowestFootHeight, TakesTheMinimumOverFootJoints) {
  RowMatrixXd joints = RowMatrixXd::Constant(3, 66, 1.0);
  joints(1, 3 * 10 + 1) = -0.02;  // left foot
  joints(2, 3 * 15 + 1) = -5.0;   // head: not a foot joint
  EXPECT_DOUBLE_EQ(LowestFootHeight(joints), -0.02);
}

TEST(MeasureFootSlide, CountsOnlyFlaggedTransitions) {
  RowMatrixXd joints = RowMatrixXd::Zero(3, 66);
  joints(1, 3 * 7 + 0) = 0.03;  // left ankle: 3 cm in x, then 4 cm in z
  joints(2, 3 * 7 + 0) = 0.03;
  joints(2, 3 * 7 + 2) = 0.04;
  joints(2, 3 * 8 + 1) = 0.5;  // right ankle rises: vertical, not a slide
  RowMatrixXi transitions = RowMatrixXi::Zero(2, 4);
  transitions(1, 0) = 1;
  transitions(1, 2) = 1;
  const FootSlide slide = MeasureFootSlide(joints, transitions);
  EXPECT_EQ(slide.num_contacts, 2);
  EXPECT_NEAR(slide.max_m, 0.04, 1e-12);
  EXPECT_NEAR(slide.mean_m, 0.02, 1e-12);
}

TEST(ContactTransitions, NeedBothFrames) {
  RowMatrixXi frames(3, 4);
  frames << 1, 1, 0, 1,  //
      1, 0, 0, 1,        //
      0, 0, 1, 1;
  RowMatrixXi expected(2, 4);
  expected << 1, 0, 0, 1,  //
      0, 0, 0, 1;
  EXPECT_EQ(ContactTransitions(frames), expected);
}

TEST(DetectContacts, GatesOnHeightAndSpeed) {
  RowMatrixXd joints = RowMatrixXd::Zero(3, 66);
  joints(1, 3 * 10 + 0) = 0.05;  // left foot: 5 cm step, too fast
  joints(2, 3 * 10 + 0) = 0.05;
  joints.col(3 * 8 + 1).setConstant(0.2);  // right ankle: too high
  const RowMatrixXi c = DetectContacts(joints);
  EXPECT_EQ(c(0, 0), 1);  // left ankle still
  EXPECT_EQ(c(0, 1), 0);
  EXPECT_EQ(c(1, 1), 1);
  EXPECT_EQ(c(0, 2), 0);
}

TEST(MaxRotation6dJump, SkipsTheFirstStep) {
  RowMatrixXf f = RowMatrixXf::Zero(4, motion::kFeatureDim);
  f(1, motion::Rot6dIndex(5)) = 3.0f;  // row 0 → 1: ignored (quirk Q2)
  f(1, motion::Rot6dIndex(5) + 1) = 0.0f;
  f(2, motion::Rot6dIndex(5)) = 3.3f;
  f(2, motion::Rot6dIndex(5) + 1) = 0.4f;
  f.row(3) = f.row(2);
  EXPECT_NEAR(MaxRotation6dJump(f), 0.5, 1e-6);
}

TEST(ClipDescriptor, IsMeanThenStd) {
  RowMatrixXf f = RowMatrixXf::Zero(2, motion::kFeatureDim);
  f(0, 3) = 1.0f;
  f(1, 3) = 3.0f;
  const Eigen::VectorXd d = ClipDescriptor(f);
  ASSERT_EQ(d.size(), 2 * motion::kFeatureDim);
  EXPECT_DOUBLE_EQ(d[3], 2.0);
  EXPECT_DOUBLE_EQ(d[motion::kFeatureDim + 3], 1.0);
}

TEST(NearestCentroid, SeparatesTwoClusters) {
  RowMatrixXd x(4, 2);
  x << 0, 0, 0.2, 0.1, 5, 5, 5.1, 4.8;
  NearestCentroid classifier;
  classifier.Fit(x, {0, 0, 1, 1}, 2);
  EXPECT_EQ(classifier.Predict(Eigen::Vector2d(0.5, 0.3)), 0);
  EXPECT_EQ(classifier.Predict(Eigen::Vector2d(4.0, 4.5)), 1);
  EXPECT_DOUBLE_EQ(classifier.Accuracy(x, {0, 0, 1, 1}), 1.0);
}

// ---- the generator against the targets --------------------------------------

constexpr int kPerAction = 10;

struct ClipStats {
  std::vector<SynthMotion> motions;
  std::vector<RowMatrixXf> features;
  std::vector<RowMatrixXf> global_positions;  // FeatureExtras::global_positions
};

const ClipStats& Clips(uint64_t seed) {
  static std::map<uint64_t, ClipStats>* cache =
      new std::map<uint64_t, ClipStats>;
  auto it = cache->find(seed);
  if (it != cache->end()) return it->second;
  ClipStats& stats = (*cache)[seed];
  SynthOptions options;
  options.num_motions = kPerAction * kNumActions;
  options.seed = seed;
  stats.motions = GenerateSynthetic(options);
  for (const SynthMotion& m : stats.motions) {
    motion::FeatureOptions feature_options;
    feature_options.source = m.name;
    motion::FeatureExtras extras;
    stats.features.push_back(
        motion::ExtractFeatures(m.joints, feature_options, &extras));
    stats.global_positions.push_back(extras.global_positions);
  }
  return stats;
}

TEST(Plausibility, FeetOnTheFloor) {
  double lowest = 1e9, highest_min = -1e9;
  for (const SynthMotion& m : Clips(0).motions) {
    const double h = LowestFootHeight(m.joints);
    lowest = std::min(lowest, h);
    highest_min = std::max(highest_min, h);
    EXPECT_GE(h, -0.01) << m.name;
    EXPECT_LE(h, 0.01) << m.name << ": feet must touch the floor";
  }
  std::printf("lowest foot height: %.6f m (highest per-clip minimum %.6f m)\n",
              lowest,
              highest_min);
}

TEST(Plausibility, PlantedFeetDoNotSlide) {
  // The generator's own contact flags are the oracle. The HumanML3D-style
  // detector (below 5 cm and under its 0.002 m² per-frame rule) is reported
  // only: it also fires on a foot just leaving or reaching the floor, and
  // its speed rule alone caps what it can measure at 4.47 cm.
  double worst = 0.0, worst_detected = 0.0;
  int64_t contacts = 0, detected = 0;
  for (const SynthMotion& m : Clips(0).motions) {
    const FootSlide own =
        MeasureFootSlide(m.joints, ContactTransitions(m.contacts));
    const FootSlide found =
        MeasureFootSlide(m.joints, DetectContacts(m.joints));
    EXPECT_LE(own.max_m, 0.02) << m.name;
    EXPECT_GT(own.num_contacts, 0) << m.name;
    worst = std::max(worst, own.max_m);
    worst_detected = std::max(worst_detected, found.max_m);
    contacts += own.num_contacts;
    detected += found.num_contacts;
  }
  std::printf(
      "max contact-foot slide: %.6f m/frame over %lld generator contacts; "
      "detector: %.4f m/frame over %lld detected contacts\n",
      worst,
      static_cast<long long>(contacts),
      worst_detected,
      static_cast<long long>(detected));
}

TEST(Plausibility, NoRotationJumps) {
  const ClipStats& clips = Clips(0);
  std::vector<double> raw(kNumActions, 0.0), conditioned(kNumActions, 0.0);
  for (size_t i = 0; i < clips.motions.size(); ++i) {
    const double jump = MaxConditionedRotation6dJump(clips.features[i],
                                                     clips.global_positions[i]);
    EXPECT_LE(jump, 0.5) << clips.motions[i].name;
    const int a = clips.motions[i].action_id;
    conditioned[a] = std::max(conditioned[a], jump);
    raw[a] = std::max(raw[a], MaxRotation6dJump(clips.features[i]));
  }
  for (int a = 0; a < kNumActions; ++a) {
    std::printf("max 6D jump %-16s %.4f (all joint-steps %.4f)\n",
                ActionName(static_cast<Action>(a)),
                conditioned[a],
                raw[a]);
  }
}

TEST(Plausibility, NearestCentroidSeparatesActions) {
  auto descriptors = [](const ClipStats& clips, std::vector<int>* labels) {
    RowMatrixXd x(clips.motions.size(), 2 * motion::kFeatureDim);
    for (size_t i = 0; i < clips.motions.size(); ++i) {
      x.row(i) = ClipDescriptor(clips.features[i]).transpose();
      labels->push_back(clips.motions[i].action_id);
    }
    return x;
  };
  std::vector<int> train_labels, test_labels;
  const RowMatrixXd train = descriptors(Clips(0), &train_labels);
  const RowMatrixXd test = descriptors(Clips(100000), &test_labels);
  NearestCentroid classifier;
  classifier.Fit(train, train_labels, kNumActions);
  const double accuracy = classifier.Accuracy(test, test_labels);
  for (size_t i = 0; i < test_labels.size(); ++i) {
    const int predicted = classifier.Predict(test.row(i).transpose());
    if (predicted != test_labels[i]) {
      std::printf("misclassified %s as %s\n",
                  Clips(100000).motions[i].name.c_str(),
                  ActionName(static_cast<Action>(predicted)));
    }
  }
  std::printf("nearest-centroid action accuracy: %.4f (%zu held-out clips)\n",
              accuracy,
              test_labels.size());
  EXPECT_GE(accuracy, 0.95);
}

}  // namespace
}  // namespace comand::synth
