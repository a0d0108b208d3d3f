// The one training loop (stages/nn/train_loop.h): bit-exact resume after a
// simulated kill, best-epoch selection, the no-validation case, drop_last,
// the checkpoint cadence, custom samplers and seeds, and progress counted
// in steps.

#include "stages/nn/train_loop.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/dropout.h>
#include <torch/nn/modules/linear.h>
#include <torch/types.h>
#include <torch/utils.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/logging.h"
#include "tests/testing/test_util.h"

namespace comand::torch_stages {
namespace {

// y = x·w on 20 samples; the loss adds dropout (libtorch's generator) and
// noise from the step's std::mt19937_64, so both seeds matter.
struct ToyProblem {
  torch::nn::Linear model{nullptr};
  torch::Tensor x, y;
  TrainLoopSpec spec;
  int64_t steps_run = 0;
  int64_t throw_at = -1;  // simulated kill inside this step

  explicit ToyProblem(int64_t steps) {
    torch::manual_seed(3);
    x = torch::randn({20, 4});
    y = x.matmul(torch::tensor({1.f, -2.f, 0.5f, 3.f})).unsqueeze(1);
    model = torch::nn::Linear(4, 1);
    spec.name = "toy";
    spec.model = model.ptr();
    spec.num_samples = 20;
    spec.batch_size = 6;  // 4 steps per epoch, the last one short
    spec.steps = steps;
    spec.seed = 5;
    spec.lr = 1e-2;
    spec.train_loss = [this](const std::vector<int64_t>& idx,
                             std::mt19937_64* rng) {
      if (steps_run == throw_at) throw std::runtime_error("killed");
      ++steps_run;
      const torch::Tensor i = torch::tensor(idx);
      const float noise =
          std::uniform_real_distribution<float>(-0.1f, 0.1f)(*rng);
      const torch::Tensor in =
          torch::dropout(x.index_select(0, i), 0.2, /*train=*/true);
      return torch::mse_loss(model(in) + noise, y.index_select(0, i));
    };
    spec.val_loss = [this] {
      return torch::mse_loss(model(x), y).item<double>();
    };
  }
  torch::Tensor Weights() const {
    std::vector<torch::Tensor> flat;
    for (const auto& p : model->parameters()) flat.push_back(p.reshape({-1}));
    return torch::cat(flat).detach().clone();
  }
};

class TrainLoopTest : public ::testing::Test {
 protected:
  void SetUp() override { at::set_num_threads(1); }
  std::string dir_ = testing::TestDir();
};

TEST_F(TrainLoopTest, ResumesBitForBitAfterKill) {
  ToyProblem a(14);
  CheckpointStore store_a(dir_ + "/a", "key");
  const TrainLoopResult ra = RunTrainLoop(a.spec, &store_a);
  EXPECT_EQ(ra.steps_per_epoch, 4);
  EXPECT_EQ(ra.total_steps, 14);
  ASSERT_EQ(ra.epochs.size(), 4u);  // 4 + 4 + 4 + 2 steps
  EXPECT_EQ(ra.epochs.back()["steps"], 14);
  EXPECT_EQ(ra.step_losses.size(), 14u);

  // Killed inside step 9: the last checkpoint is the end of epoch 1.
  ToyProblem c(14);
  c.throw_at = 9;
  CheckpointStore store_c(dir_ + "/c", "key");
  EXPECT_THROW(RunTrainLoop(c.spec, &store_c), std::runtime_error);
  ASSERT_EQ(store_c.LatestStep().value_or(-1), 8);
  ToyProblem d(14);
  CheckpointStore store_d(dir_ + "/c", "key");
  const TrainLoopResult rd = RunTrainLoop(d.spec, &store_d);
  EXPECT_EQ(rd.resumed_from_step, 8);
  EXPECT_EQ(d.steps_run, 6);
  EXPECT_TRUE(a.Weights().equal(d.Weights())) << "resumed run differs";
  EXPECT_EQ(rd.epochs, ra.epochs);
  EXPECT_EQ(rd.kept_epoch, ra.kept_epoch);
  EXPECT_EQ(
      std::vector<double>(ra.step_losses.begin() + 8, ra.step_losses.end()),
      rd.step_losses);
}

TEST_F(TrainLoopTest, RejectsCheckpointOfAnotherSeed) {
  ToyProblem a(8);
  CheckpointStore store(dir_, "key");
  RunTrainLoop(a.spec, &store);
  ToyProblem b(12);
  b.spec.seed = 6;
  CheckpointStore again(dir_, "key");
  EXPECT_THROW(RunTrainLoop(b.spec, &again), InputError);
}

TEST_F(TrainLoopTest, KeepsBestEpoch) {
  // Scripted validation losses: epoch 1 is the best.
  for (const bool with_store : {true, false}) {
    ToyProblem p(16);
    const std::vector<double> scripted = {3.0, 1.0, 2.0, 1.5};
    std::vector<torch::Tensor> weights;
    p.spec.val_loss = [&] {
      weights.push_back(p.Weights());
      return scripted[weights.size() - 1];
    };
    const std::string dir = dir_ + (with_store ? "/store" : "/memory");
    CheckpointStore store(dir, "key");
    const TrainLoopResult r =
        RunTrainLoop(p.spec, with_store ? &store : nullptr);
    ASSERT_EQ(weights.size(), 4u);
    EXPECT_EQ(r.kept_epoch, 1);
    EXPECT_TRUE(p.Weights().equal(weights[1])) << "with store " << with_store;
    EXPECT_EQ(r.epochs[2]["val_loss"], 2.0);
    EXPECT_EQ(std::filesystem::exists(dir + "/best.pt"), with_store);
  }
}

TEST_F(TrainLoopTest, KeepsLastEpochWithoutValidation) {
  // No validation callback: final weights, null val_loss, no best.pt.
  ToyProblem p(12);
  p.spec.val_loss = nullptr;
  CheckpointStore store(dir_ + "/none", "key");
  const TrainLoopResult r = RunTrainLoop(p.spec, &store);
  EXPECT_EQ(r.kept_epoch, 2);
  EXPECT_TRUE(r.epochs[0]["val_loss"].is_null());
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/none/best.pt"));
  // A NaN validation loss (an empty validation set) keeps the last epoch.
  ToyProblem q(12);
  q.spec.val_loss = [] { return std::nan(""); };
  CheckpointStore store_q(dir_ + "/nan", "key");
  const TrainLoopResult rq = RunTrainLoop(q.spec, &store_q);
  EXPECT_EQ(rq.kept_epoch, 2);
  EXPECT_TRUE(rq.epochs[2]["val_loss"].is_null());
  EXPECT_TRUE(p.Weights().equal(q.Weights()));
}

TEST_F(TrainLoopTest, DropLastAndCheckpointCadence) {
  ToyProblem p(0);
  p.spec.epochs = 5;
  p.spec.drop_last = true;          // 20 div 6 = 3 steps per epoch
  p.spec.checkpoint_min_steps = 5;  // epoch ends 3, 6, 9, 12, 15: 6, 12, 15
  std::vector<size_t> sizes;
  const auto loss = p.spec.train_loss;
  p.spec.train_loss = [&](const std::vector<int64_t>& idx,
                          std::mt19937_64* rng) {
    sizes.push_back(idx.size());
    return loss(idx, rng);
  };
  CheckpointStore store(dir_, "key", /*keep_last=*/10);
  const TrainLoopResult r = RunTrainLoop(p.spec, &store);
  EXPECT_EQ(r.steps_per_epoch, 3);
  EXPECT_EQ(r.total_steps, 15);
  EXPECT_EQ(sizes, std::vector<size_t>(15, 6));
  for (int64_t step : {3, 9}) EXPECT_FALSE(exists(store.PathFor(step)));
  for (int64_t step : {6, 12, 15}) EXPECT_TRUE(exists(store.PathFor(step)));
}

TEST_F(TrainLoopTest, UsesCustomSamplerAndSeeds) {
  ToyProblem p(3);
  std::vector<int64_t> sampled, seeded;
  p.spec.sample = [&](int64_t step) {
    sampled.push_back(step);
    return std::vector<int64_t>{step, step + 1};
  };
  p.spec.step_seeds = [&](int64_t step) {
    seeded.push_back(step);
    StepSeeds s;
    s.seed_torch = false;
    return s;
  };
  torch::manual_seed(77);
  const torch::Tensor expected = torch::rand({1});
  torch::manual_seed(77);
  p.spec.val_loss = nullptr;
  p.spec.train_loss = [&](const std::vector<int64_t>& idx,
                          std::mt19937_64* /*rng*/) {
    EXPECT_EQ(idx.size(), 2u);
    return torch::mse_loss(p.model(p.x.index_select(0, torch::tensor(idx))),
                           p.y.index_select(0, torch::tensor(idx)));
  };
  RunTrainLoop(p.spec, nullptr);
  EXPECT_EQ(sampled, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(seeded, (std::vector<int64_t>{0, 1, 2}));
  // seed_torch = false leaves libtorch's generator where it was.
  EXPECT_TRUE(torch::rand({1}).equal(expected));
}

TEST(TrainLoopProgress, CountsSteps) {
  Progress steps("train", 10, 0.0, "steps");
  steps.Update(5);
  EXPECT_NE(steps.Line().find("steps/s"), std::string::npos);
  EXPECT_EQ(steps.Line().find("items"), std::string::npos);
  Progress items("ingest", 10, 0.0);
  items.Update(5);
  EXPECT_NE(items.Line().find("items/s"), std::string::npos);
}

}  // namespace
}  // namespace comand::torch_stages
