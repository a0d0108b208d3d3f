#include "stages/pae/torch/pae_train.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"
#include "tests/testing/test_util.h"

namespace comand::torch_stages {
namespace {

PaeOptions SmokeOptions() {
  PaeOptions options;
  options.hidden_channels = 8;
  options.latent_channels = 4;
  return options;
}

// Synthetic PAE windows (models.md §7): [n, 67, 41], each a linear mix of 3
// sinusoids (F 0.5-4.5 Hz, A in [0, 1], random phase, offset N(0, 0.5²)),
// through a fixed random 67×3 mixing matrix, plus noise of std 0.05. Drawn
// from torch's global RNG.
torch::Tensor SyntheticWindows(int64_t n) {
  const torch::Tensor t = torch::linspace(-1.0, 1.0, 41);  // seconds
  const torch::Tensor freq = 0.5 + 4.0 * torch::rand({n, 3, 1});
  const torch::Tensor amp = torch::rand({n, 3, 1});
  const torch::Tensor phase = 2.0 * M_PI * torch::rand({n, 3, 1});
  const torch::Tensor offset = 0.5 * torch::randn({n, 3, 1});
  const torch::Tensor sources =
      amp * torch::sin(2.0 * M_PI * freq * t + phase) + offset;  // [n, 3, 41]
  const torch::Tensor mix = torch::randn({67, 3}) / std::sqrt(3.0);
  return torch::matmul(mix, sources) + 0.05 * torch::randn({n, 67, 41});
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Gathers the trainer's next batch from `windows` and takes one step.
float Step(PaeTrainer* trainer, const torch::Tensor& windows) {
  const std::vector<int64_t> idx = trainer->BatchIndices();
  return trainer->TrainStep(windows.index_select(0, torch::tensor(idx)))
      .item<float>();
}

float EvalLoss(PeriodicAutoencoder& model, const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  return torch::mse_loss(model(x).reconstruction, x).item<float>();
}

class PaeTrainTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::manual_seed(0); }
};

TEST(PaeSchedule, CosineValuesAtStartMiddleEnd) {
  PaeOptions options;           // lr 1e-4 -> 1e-7 over 10 epochs, wd 1e-4
  const int64_t windows = 320;  // n = 10 batches per epoch
  EXPECT_EQ(PaeStepsPerEpoch(windows, 32), 10);
  EXPECT_EQ(PaeTotalSteps(options, windows), 100);
  const PaeSchedule start = PaeScheduleAt(options, windows, 0);
  EXPECT_DOUBLE_EQ(start.epoch, 0.0);
  EXPECT_DOUBLE_EQ(start.lr, 1e-4);
  // 1e-4 · 1 · sqrt(32 / (320 · 10)) = 1e-5
  EXPECT_NEAR(start.weight_decay, 1e-5, 1e-15);
  const PaeSchedule mid = PaeScheduleAt(options, windows, 50);
  EXPECT_DOUBLE_EQ(mid.epoch, 5.0);
  EXPECT_NEAR(mid.eta, 0.5, 1e-12);
  EXPECT_NEAR(mid.lr, 1e-7 + (1e-4 - 1e-7) * 0.5, 1e-15);
  EXPECT_NEAR(mid.weight_decay, 0.5e-5, 1e-15);
  const PaeSchedule quarter = PaeScheduleAt(options, windows, 25);
  EXPECT_DOUBLE_EQ(quarter.epoch, 2.5);
  EXPECT_NEAR(quarter.eta, 0.5 * (1 + std::cos(M_PI / 4)), 1e-12);
  const PaeSchedule end = PaeScheduleAt(options, windows, 100);
  EXPECT_NEAR(end.lr, 1e-7, 1e-15);
  EXPECT_NEAR(end.weight_decay, 0.0, 1e-15);
  // The last step is just short of the end of the period.
  EXPECT_GT(PaeScheduleAt(options, windows, 99).lr, 1e-7);
}

TEST(PaeSchedule, StepsBudgetSetsThePeriod) {
  PaeOptions options;
  options.steps = 50;  // with n = 10: a period of 5 epochs
  EXPECT_EQ(PaeTotalSteps(options, 320), 50);
  EXPECT_NEAR(PaeScheduleAt(options, 320, 25).eta, 0.5, 1e-12);
  EXPECT_NEAR(PaeScheduleAt(options, 320, 50).lr, 1e-7, 1e-15);
  // wd uses the 5-epoch period: 1e-4 · sqrt(32 / (320 · 5)).
  EXPECT_NEAR(PaeScheduleAt(options, 320, 0).weight_decay,
              1e-4 * std::sqrt(0.02),
              1e-15);
}

TEST(EpochPermutation, IsSeededPermutationPerEpoch) {
  const std::vector<int64_t> a = EpochPermutation(1000, 23456, 0);
  EXPECT_EQ(std::set<int64_t>(a.begin(), a.end()).size(), 1000u);
  EXPECT_EQ(*std::min_element(a.begin(), a.end()), 0);
  EXPECT_EQ(*std::max_element(a.begin(), a.end()), 999);
  EXPECT_EQ(a, EpochPermutation(1000, 23456, 0));
  EXPECT_NE(a, EpochPermutation(1000, 23456, 1));
  EXPECT_NE(a, EpochPermutation(1000, 23457, 0));
  EXPECT_EQ(EpochPermutation(1, 5, 3), std::vector<int64_t>{0});
}

TEST_F(PaeTrainTest, BatchesCoverEachEpochOnce) {
  PeriodicAutoencoder model(SmokeOptions());
  PaeOptions options = SmokeOptions();
  options.steps = 8;
  PaeTrainer trainer(model, options, 100, 7);  // n = 4, last batch 4
  EXPECT_EQ(trainer.StepsPerEpoch(), 4);
  const torch::Tensor windows = torch::randn({100, 67, 41});
  std::vector<int64_t> seen;
  std::vector<size_t> sizes;
  for (int i = 0; i < 4; ++i) {
    const std::vector<int64_t> idx = trainer.BatchIndices();
    sizes.push_back(idx.size());
    seen.insert(seen.end(), idx.begin(), idx.end());
    trainer.TrainStep(windows.index_select(0, torch::tensor(idx)));
  }
  EXPECT_EQ(sizes, (std::vector<size_t>{32, 32, 32, 4}));
  EXPECT_EQ(seen, EpochPermutation(100, 7, 0));
  EXPECT_EQ(trainer.StepIndex(), 4);
}

TEST_F(PaeTrainTest, GradientsAreFiniteAfterOneStep) {
  PeriodicAutoencoder model(SmokeOptions());
  PaeTrainer trainer(model, SmokeOptions(), 64, 1);
  const torch::Tensor before = torch::cat([&] {
                                 std::vector<torch::Tensor> v;
                                 for (const auto& p : model->parameters())
                                   v.push_back(p.flatten());
                                 return v;
                               }())
                                   .clone();
  const float loss =
      trainer.TrainStep(torch::randn({32, 67, 41})).item<float>();
  EXPECT_TRUE(std::isfinite(loss));
  std::vector<torch::Tensor> after;
  for (const auto& item : model->named_parameters()) {
    const torch::Tensor& g = item.value().grad();
    ASSERT_TRUE(g.defined()) << item.key();
    EXPECT_TRUE(torch::isfinite(g).all().item<bool>()) << item.key();
    EXPECT_TRUE(torch::isfinite(item.value()).all().item<bool>());
    after.push_back(item.value().flatten());
  }
  // Every parameter moves, by about lr at Adam's first step (the biases of
  // e1 and d1, with rounding-level gradients, by their decay).
  const torch::Tensor delta = (torch::cat(after) - before).abs();
  EXPECT_GT(delta.min().item<double>(), 0.0);
  EXPECT_LT(delta.max().item<double>(), 2e-4);
}

TEST_F(PaeTrainTest, ShortTrainingHalvesTheLoss) {
  const torch::Tensor windows = SyntheticWindows(1024);
  const torch::Tensor probe = windows.slice(0, 0, 128);
  PaeOptions options = SmokeOptions();
  options.steps = 300;
  options.lr = 1e-3;
  options.lr_min = 1e-5;
  PeriodicAutoencoder model(options);
  PaeTrainer trainer(model, options, windows.size(0), 23456);
  const float initial = EvalLoss(model, probe);
  while (!trainer.Done()) Step(&trainer, windows);
  const float final_loss = EvalLoss(model, probe);
  RecordProperty("loss_ratio", std::to_string(final_loss / initial));
  EXPECT_LE(final_loss, 0.5f * initial)
      << "initial " << initial << ", final " << final_loss;
}

// Resumption is bit-exact at a fixed thread count (style.md §8): checked on
// one and on two intra-op threads.
class PaeResumeTest : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    threads_ = at::get_num_threads();
    at::set_num_threads(GetParam());
    torch::manual_seed(0);
  }
  void TearDown() override { at::set_num_threads(threads_); }
  int threads_ = 1;
};

TEST_P(PaeResumeTest, ResumeEqualsUninterruptedRun) {
  const std::string dir = testing::TestDir();
  const torch::Tensor windows = SyntheticWindows(100);  // n = 4 per epoch
  PaeOptions options = SmokeOptions();
  options.steps = 11;
  options.lr = 1e-3;

  torch::manual_seed(5);
  PeriodicAutoencoder straight(options);
  PaeTrainer a(straight, options, 100, 42);
  std::vector<float> losses_a;
  while (!a.Done()) losses_a.push_back(Step(&a, windows));

  torch::manual_seed(5);
  PeriodicAutoencoder first(options);
  PaeTrainer b(first, options, 100, 42);
  std::vector<float> losses_b;
  for (int i = 0; i < 6; ++i) losses_b.push_back(Step(&b, windows));
  b.Save(dir + "/pae.ckpt");  // mid-epoch: step 6 is batch 2 of epoch 1

  torch::manual_seed(99);  // different weights, overwritten by Load()
  PeriodicAutoencoder resumed(options);
  PaeTrainer c(resumed, options, 100, 42);
  c.Load(dir + "/pae.ckpt");
  EXPECT_EQ(c.StepIndex(), 6);
  while (!c.Done()) losses_b.push_back(Step(&c, windows));

  EXPECT_EQ(losses_a, losses_b);
  const auto pa = straight->named_parameters();
  const auto pc = resumed->named_parameters();
  for (const auto& item : pa) {
    EXPECT_TRUE(torch::equal(item.value(), pc[item.key()])) << item.key();
  }
  // A trained model (parameters are views of the trainer's flat buffer)
  // saves and loads like any other, without copies of the whole buffer.
  torch::save(straight, dir + "/trained.pt");
  torch::save(PeriodicAutoencoder(options), dir + "/fresh.pt");
  EXPECT_LT(std::filesystem::file_size(dir + "/trained.pt"),
            std::filesystem::file_size(dir + "/fresh.pt") + 4096);
  PeriodicAutoencoder reloaded(options);
  torch::load(reloaded, dir + "/trained.pt");
  const auto pr = reloaded->named_parameters();
  for (const auto& item : pa) {
    EXPECT_TRUE(torch::equal(item.value(), pr[item.key()])) << item.key();
  }
  // The same state writes the same bytes.
  std::filesystem::create_directories(dir + "/a");
  std::filesystem::create_directories(dir + "/c");
  a.Save(dir + "/a/end.ckpt");
  c.Save(dir + "/c/end.ckpt");
  EXPECT_EQ(ReadBytes(dir + "/a/end.ckpt"), ReadBytes(dir + "/c/end.ckpt"));
}

INSTANTIATE_TEST_SUITE_P(Threads, PaeResumeTest, ::testing::Values(1, 2));

TEST_F(PaeTrainTest, LoadRejectsOtherSeed) {
  const std::string path = testing::TestDir() + "/pae.ckpt";
  PeriodicAutoencoder model(SmokeOptions());
  PaeTrainer trainer(model, SmokeOptions(), 64, 1);
  trainer.Save(path);
  PaeTrainer other(PeriodicAutoencoder(SmokeOptions()), SmokeOptions(), 64, 2);
  EXPECT_THROW(other.Load(path), InputError);
  PaeTrainer smaller(
      PeriodicAutoencoder(SmokeOptions()), SmokeOptions(), 63, 1);
  EXPECT_THROW(smaller.Load(path), InputError);
}

TEST_F(PaeTrainTest, ThrowsOnOversizedBatch) {
  PaeTrainer trainer(
      PeriodicAutoencoder(SmokeOptions()), SmokeOptions(), 64, 1);
  EXPECT_THROW(trainer.TrainStep(torch::randn({33, 67, 41})), c10::Error);
  EXPECT_THROW(trainer.TrainStep(torch::randn({4, 66, 41})), c10::Error);
}

}  // namespace
}  // namespace comand::torch_stages
