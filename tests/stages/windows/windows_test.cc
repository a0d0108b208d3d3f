#include "stages/windows/windows.h"

#include <gtest/gtest.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/engine/registry.h"
#include "pipeline/engine/runner.h"
#include "stages/ingest/motion_store.h"
#include "stages/pae/pae_options.h"
#include "stages/windows/windows_stage.h"
#include "tests/testing/test_util.h"

namespace comand::stages {
namespace {

TEST(Windows, LatentCountsAndCentresFollowTheSpec) {
  EXPECT_EQ(NumLatents(196), 10);
  EXPECT_EQ(NumLatents(40), 2);
  EXPECT_EQ(NumLatents(29), 1);
  EXPECT_EQ(NumLatents(30), 2);  // floor(1.5 + 0.5)
  EXPECT_EQ(NumLatents(5), 1);
  WindowSet s;
  AddLatentWindows(3, 40, 41, &s);
  // models.md §1.4: a 40-frame clip gets centres 10 and 30, replicating 10 and
  // 11 frames.
  EXPECT_EQ(s.centre, (std::vector<int32_t>{10, 30}));
  EXPECT_EQ(s.clamped, (std::vector<int32_t>{10, 11}));
  EXPECT_EQ(s.motion, (std::vector<int32_t>{3, 3}));
  WindowSet short_clip;
  AddLatentWindows(0, 5, 41, &short_clip);
  EXPECT_EQ(short_clip.centre, (std::vector<int32_t>{4}));  // min(10, N - 1)
}

TEST(Windows, TrainWindowsEveryStrideFrames) {
  WindowSet s;
  AddTrainWindows(1, 12, 5, 41, &s);
  EXPECT_EQ(s.centre, (std::vector<int32_t>{0, 5, 10}));
  EXPECT_EQ(s.clamped[0],
            20 + 9);  // 20 before the start, 20 - 11 after the end
}

TEST(Windows, GatherIsChannelMajorNormalisedAndClamped) {
  RowMatrixXf f = RowMatrixXf::Zero(3, 263);
  for (int t = 0; t < 3; ++t) {
    for (int c = 0; c < 67; ++c) f(t, c) = 100.f * t + c;
  }
  Eigen::VectorXf mean = Eigen::VectorXf::Constant(263, 1.f),
                  std = Eigen::VectorXf::Constant(263, 2.f);
  WindowSet s;
  s.motion = {0};
  s.centre = {1};
  s.clamped = {0};
  const std::vector<float> w = GatherWindows({&f}, mean, std, s, {}, 5);
  ASSERT_EQ(w.size(), 67u * 5);
  // Frames centre-2..centre+2 = -1, 0, 1, 2, 3 -> clamped 0, 0, 1, 2, 2.
  const int frames[5] = {0, 0, 1, 2, 2};
  for (int c : {0, 7, 66}) {
    for (int k = 0; k < 5; ++k)
      EXPECT_FLOAT_EQ(w[c * 5 + k], (100.f * frames[k] + c - 1.f) / 2.f)
          << c << " " << k;
  }
}

// The channel-list gather reads the named channels in that order, each with
// its own Mean/Std; the PAE inputs name the documented 263-d slices.
TEST(Windows, GatherReadsTheNamedChannels) {
  RowMatrixXf f(2, 263);
  for (int t = 0; t < 2; ++t) {
    for (int c = 0; c < 263; ++c) f(t, c) = 1000.f * t + c;
  }
  Eigen::VectorXf mean = Eigen::VectorXf::Zero(263),
                  std = Eigen::VectorXf::Ones(263);
  std[200] = 4.f;
  WindowSet s;
  s.motion = {0};
  s.centre = {0};
  s.clamped = {1};
  const std::vector<float> w =
      GatherWindows({&f}, mean, std, s, {}, 3, {200, 5});
  ASSERT_EQ(w.size(), 2u * 3);
  // Frames -1, 0, 1 -> 0, 0, 1; channel 200 first, then 5.
  EXPECT_FLOAT_EQ(w[0], 200.f / 4);
  EXPECT_FLOAT_EQ(w[2], 1200.f / 4);
  EXPECT_FLOAT_EQ(w[3], 5.f);
  EXPECT_FLOAT_EQ(w[5], 1005.f);
  const std::vector<int> position = PaeInputChannels("position"),
                         velocity = PaeInputChannels("velocity"),
                         both = PaeInputChannels("position_velocity");
  ASSERT_EQ(position.size(), 67u);
  EXPECT_EQ(position.back(), 66);
  ASSERT_EQ(velocity.size(), 70u);  // root 4 + 22 joints x 3
  EXPECT_EQ(velocity[3], 3);
  EXPECT_EQ(velocity[4], 193);
  EXPECT_EQ(velocity.back(), 258);
  ASSERT_EQ(both.size(), 133u);
  EXPECT_EQ(both[67], 193);
  EXPECT_THROW(PaeInputChannels("rotation"), std::invalid_argument);
  EXPECT_EQ(
      ReadPaeOptions(Config::FromString("x.yaml", "pae:\n  input: velocity\n")
                         .Section("pae"))
          .input_channels,
      70);
}

TEST(WindowsStage, RejectsEvenWindowAndZeroStride) {
  try {
    stage::windows::Spec().params(
        Config::FromString("x.yaml", "pae:\n  window_length: 40\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "x.yaml:2: pae.window_length: must be odd (a centred window), got 40");
  }
  EXPECT_THROW(stage::windows::Spec().params(Config::FromString(
                   "x.yaml", "windows:\n  train_stride: 0\n")),
               InputError);
}

TEST(WindowsStage, NominalWritesBothSetsForEveryMotion) {
  const std::string work = testing::TestDir();
  const Config config =
      Config::Load(testing::SourceDir() + "/configs/smoke.yaml",
                   {"ingest.synthetic.num_motions=24"});
  const Registry registry = DefaultRegistry();
  Runner(registry, config, {work, "windows", {}}).Run();
  const MotionStore store = ReadMotionStore(work + "/ingest/motions.h5");
  Hdf5Reader r(work + "/windows/windows.h5");
  const auto lm = r.ReadI32("/latent/motion");
  const auto tm = r.ReadI32("/train/motion");
  int64_t expected_latent = 0, expected_train = 0;
  for (const MotionRecord& m : store.motions) {
    expected_latent += NumLatents(m.features.rows());
    if (m.split == Split::kTrain)
      expected_train += (m.features.rows() - 1) / 5 + 1;
  }
  EXPECT_EQ(static_cast<int64_t>(lm.size()), expected_latent);
  EXPECT_EQ(static_cast<int64_t>(tm.size()), expected_train);
  for (int32_t m : tm) EXPECT_EQ(store.motions[m].split, Split::kTrain);
  EXPECT_EQ(r.ReadAttribute("/", "window_length"), "41");
}

}  // namespace
}  // namespace comand::stages
