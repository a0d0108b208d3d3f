#include "stages/clusters/cluster_features.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stages/ingest/motion_store.h"

namespace comand::clusters {
namespace {

constexpr int kChannels = 2;  // C
constexpr int kWindow = 41;   // Tw

// 4 motions of 60 random frames, 3 latent windows each (C = 2).
struct Fixture {
  stages::MotionStore store;
  Latents latents;
  std::vector<int64_t> rows;
  std::vector<uint8_t> fit;
};

Fixture Make() {
  Fixture f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.1f, 2.0f);
  f.store.mean = Eigen::VectorXf::Zero(263);
  f.store.std = Eigen::VectorXf::Ones(263);
  const int n = 12;
  f.latents.afb.resize(n, 3 * kChannels);
  f.latents.phase.resize(n, kChannels);
  for (int m = 0; m < 4; ++m) {
    stages::MotionRecord r;
    r.features.resize(60, 263);
    for (Eigen::Index i = 0; i < r.features.size(); ++i)
      r.features.data()[i] = u(rng);
    f.store.motions.push_back(r);
    for (int j = 0; j < 3; ++j) {
      f.latents.motion.push_back(m);
      f.latents.centre.push_back(std::min(20 * j + 10, 59));
    }
  }
  for (Eigen::Index i = 0; i < f.latents.afb.size(); ++i)
    f.latents.afb.data()[i] = u(rng);
  for (Eigen::Index i = 0; i < f.latents.phase.size(); ++i)
    f.latents.phase.data()[i] = u(rng) - 1.0f;
  for (int i = 0; i < n; ++i) f.rows.push_back(i);
  f.fit.assign(n, 1);
  return f;
}

TEST(FeatureBuilder, DimsOfEveryKind) {
  const Fixture f = Make();
  FeatureBuilder b(f.store, f.latents, f.rows, f.fit, kWindow);
  for (const std::string& kind : FeatureKinds()) {
    const RowMatrixXf x = b.Build(kind, "raw");
    EXPECT_EQ(x.rows(), 12) << kind;
    EXPECT_EQ(x.cols(), FeatureDims(kind, kChannels)) << kind;
    EXPECT_TRUE(x.allFinite()) << kind;
  }
  EXPECT_EQ(FeatureDims("pca_raw", kChannels), 3 * kChannels);
  EXPECT_EQ(FeatureDims("mean_std_pca", kChannels), 3 * kChannels);
  EXPECT_EQ(FeatureDims("mean_std", kChannels), 134);
  EXPECT_EQ(FeatureDims("afb_phase", kChannels), 5 * kChannels);
}

TEST(FeatureBuilder, AfbSpeedAndLogFrequency) {
  const Fixture f = Make();
  FeatureBuilder b(f.store, f.latents, f.rows, f.fit, kWindow);
  const RowMatrixXf afb = b.Build("afb", "raw");
  const RowMatrixXf log = b.Build("afb", "log");
  const RowMatrixXf speed = b.Build("afb_speed", "raw");
  EXPECT_TRUE(afb == f.latents.afb);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < kChannels; ++j) {
      const float a = f.latents.afb(i, j), fr = f.latents.afb(i, kChannels + j),
                  b_ = f.latents.afb(i, 2 * kChannels + j);
      EXPECT_FLOAT_EQ(speed(i, j), a);
      EXPECT_FLOAT_EQ(speed(i, kChannels + j), a * fr);
      EXPECT_FLOAT_EQ(speed(i, 2 * kChannels + j), b_);
      EXPECT_FLOAT_EQ(log(i, kChannels + j), std::log(fr));
      EXPECT_FLOAT_EQ(log(i, j), a);
    }
  }
}

TEST(FeatureBuilder, PcaFeaturesAreCentredOnTheFitRows) {
  Fixture f = Make();
  for (int i = 6; i < 12; ++i) f.fit[i] = 0;
  FeatureBuilder b(f.store, f.latents, f.rows, f.fit, kWindow);
  for (const char* kind : {"pca_raw", "mean_std_pca"}) {
    const RowMatrixXf x = b.Build(kind, "raw");
    EXPECT_EQ(x.cols(), 3 * kChannels);
    const Eigen::RowVectorXd mean =
        x.topRows(6).cast<double>().colwise().mean();
    EXPECT_LT(mean.norm(), 1e-4) << kind;  // the PCA mean is the fit rows'
  }
}

TEST(Standardise, StatisticsOfTheFitRows) {
  RowMatrixXf x(4, 1);
  x << 1, 3, 100, -50;
  Standardise(&x, {1, 1, 0, 0});
  EXPECT_FLOAT_EQ(x(0, 0), -1.0f);
  EXPECT_FLOAT_EQ(x(1, 0), 1.0f);
  EXPECT_FLOAT_EQ(x(2, 0), 98.0f);
  RowMatrixXf y(2, 1);
  y << 1, 3;
  Standardise(&y, {});
  EXPECT_FLOAT_EQ(y(0, 0), -1.0f);
}

}  // namespace
}  // namespace comand::clusters
