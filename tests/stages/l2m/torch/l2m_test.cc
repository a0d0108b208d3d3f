// L2M and T2L models and the dual-encoder training loop (models.md §3, §4,
// §7): a tiny set is overfitted, blanks are handled, inference shapes, and
// training is deterministic and resumes bit for bit after a kill.

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <torch/optim/adamw.h>

#include "pipeline/core/checkpoint.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/nn/train_loop.h"
#include "stages/t2l/torch/t2l_model.h"
#include "tests/testing/test_util.h"

namespace comand::torch_stages {
namespace {

L2mOptions Smoke() {
  L2mOptions o;
  o.model_dim = 64;
  o.ff_dim = 128;
  o.num_layers = 2;
  o.num_heads = 4;
  return o;
}

// The synthetic L2M data of models.md §7: random latents (J = 3, 12 dims);
// frame t is W·l_{t/20} + sin(2πt/20)·U·l_{t/20} with fixed random W, U.
L2mBatch SyntheticBatch(int64_t n, int64_t j = 3) {
  const int64_t frames = 20 * j;
  const torch::Tensor latents = torch::randn({n, j, 12});
  const torch::Tensor w = torch::randn({12, 67}) / std::sqrt(12.0);
  const torch::Tensor u = torch::randn({12, 67}) / std::sqrt(12.0);
  const torch::Tensor t = torch::arange(frames, torch::kFloat32);
  const torch::Tensor per_frame =
      latents.repeat_interleave(20, 1);  // [n, N, 12]
  const torch::Tensor s =
      torch::sin(2.0 * M_PI * t / 20.0).view({1, frames, 1});
  L2mBatch b;
  b.latents = latents;
  b.latent_valid = torch::ones({n, j}, torch::kBool);
  b.motion = torch::matmul(per_frame, w) + s * torch::matmul(per_frame, u);
  b.motion_valid = torch::ones({n, frames}, torch::kBool);
  return b;
}

double InferenceLoss(L2mModel& model, const L2mBatch& b) {
  torch::NoGradGuard no_grad;
  model->eval();
  const double loss =
      MaskedSmoothL1(model->Decode(b.latents, b.latent_valid, b.motion_valid),
                     b.motion,
                     b.motion_valid)
          .item<double>();
  model->train();
  return loss;
}

// models.md §7 / issue #8: overfitting a handful of motions with dropout 0
// drives the inference loss to <= 0.05x its initial value within 1,000 steps.
TEST(L2m, OverfitsATinySet) {
  at::set_num_threads(1);
  torch::manual_seed(0);
  const L2mBatch batch = SyntheticBatch(8);
  L2mOptions o = Smoke();
  o.dropout = 0.0;
  L2mModel model(o, 12);
  torch::optim::AdamW opt(model->parameters(),
                          torch::optim::AdamWOptions(1e-3));
  const double initial = InferenceLoss(model, batch);
  double final_loss = initial;
  int step = 0;
  while (step < 1000 && final_loss > 0.05 * initial) {
    for (int k = 0; k < 50; ++k, ++step) {
      opt.zero_grad();
      model->Loss(batch).total.backward();
      opt.step();
    }
    final_loss = InferenceLoss(model, batch);
  }
  std::printf("L2M overfit: inference loss %.4f -> %.4f (x%.3f) in %d steps\n",
              initial,
              final_loss,
              final_loss / initial,
              step);
  EXPECT_LE(final_loss, 0.05 * initial);
}

TEST(L2m, LossTermsAndMaskedPadding) {
  torch::manual_seed(1);
  L2mBatch b = SyntheticBatch(2);
  L2mModel model(Smoke(), 12);
  model->eval();
  const L2mLosses l = model->Loss(b);
  EXPECT_TRUE(std::isfinite(l.total.item<double>()));
  EXPECT_NEAR(l.total.item<double>(),
              l.latent_path.item<double>() + l.motion_path.item<double>() +
                  1e-5 * l.similarity.item<double>(),
              1e-6);
  // Padding the second clip's last 20 frames and latent: values there do not
  // matter.
  b.motion_valid[1].slice(0, 40).fill_(false);
  b.latent_valid[1][2] = false;
  const double before = model->Loss(b).total.item<double>();
  b.motion[1].slice(0, 40).normal_();
  b.latents[1][2].normal_();
  EXPECT_NEAR(model->Loss(b).total.item<double>(), before, 1e-6);
}

TEST(L2m, BlanksKeepOneRealLatent) {
  std::mt19937_64 rng(5);
  const torch::Tensor blank = torch::full({12}, -3.f);
  torch::Tensor valid = torch::ones({64, 5}, torch::kBool);
  valid.slice(0, 0, 32).slice(1, 3).fill_(false);  // half the clips: J = 3
  torch::Tensor all = torch::randn({64, 5, 12});
  const torch::Tensor padded_before = all.slice(0, 0, 32).slice(1, 3).clone();
  const int64_t blanks = ApplyBlanks(&all, valid, blank, 1.0, &rng);
  const torch::Tensor is_blank = (all == -3.f).all(2);
  EXPECT_EQ(blanks, 32 * 2 + 32 * 4);  // all but one valid latent per clip
  EXPECT_TRUE((is_blank.logical_not() & valid).sum(1).eq(1).all().item<bool>());
  EXPECT_TRUE(all.slice(0, 0, 32).slice(1, 3).equal(padded_before));

  torch::Tensor some = torch::randn({2000, 5, 12});
  const int64_t n = ApplyBlanks(
      &some, torch::ones({2000, 5}, torch::kBool), blank, 0.2, &rng);
  EXPECT_NEAR(static_cast<double>(n) / 10000.0, 0.2, 0.02);
  torch::Tensor none = torch::randn({4, 3, 12});
  const torch::Tensor copy = none.clone();
  EXPECT_EQ(
      ApplyBlanks(&none, torch::ones({4, 3}, torch::kBool), blank, 0.0, &rng),
      0);
  EXPECT_TRUE(none.equal(copy));
}

TEST(L2m, DecodeLatentsWithBlanksGivesFramesByChannels) {
  torch::manual_seed(3);
  L2mModel model(Smoke(), 12);
  torch::Tensor l = torch::randn({4, 12});
  l[1] = torch::full({12}, -2.f);  // a blank
  const torch::Tensor x = DecodeLatents(model, l, 80);
  EXPECT_EQ(x.sizes(), (std::vector<int64_t>{80, 67}));
  EXPECT_TRUE(torch::isfinite(x).all().item<bool>());
  EXPECT_TRUE(model->is_training());                  // mode restored
  EXPECT_TRUE(DecodeLatents(model, l, 80).equal(x));  // eval: no dropout
}

TEST(T2l, HashedBagEncodesAndPredicts) {
  torch::manual_seed(4);
  T2lOptions o;
  o.text_features = "hashed_bag";
  o.text_dim = 16;
  o.hash_buckets = 64;
  o.model_dim = 32;
  o.ff_dim = 64;
  o.num_layers = 1;
  const T2lTextBackend backend(o);
  stages::StoredCaption cap;
  cap.text = "A man Walks forward";
  const std::vector<std::string> words = backend.Words(cap);
  ASSERT_EQ(words, (std::vector<std::string>{"a", "man", "walks", "forward"}));
  const std::vector<int64_t> codes = backend.Encode(words);
  ASSERT_EQ(codes.size(), 6u);
  EXPECT_EQ(codes.front(), 64);
  EXPECT_EQ(codes.back(), 65);
  EXPECT_EQ(codes[2], HashBucket("man", 64));
  T2lModel model(o, 12);
  const torch::Tensor l = PredictLatents(model, backend, words, 5);
  EXPECT_EQ(l.sizes(), (std::vector<int64_t>{5, 12}));
  EXPECT_TRUE(torch::isfinite(l).all().item<bool>());
}

// A tiny T2L task (models.md §7): 8 prototype latents, targets are 4
// prototype ids, the text names the ids with hashed words.
TEST(T2l, LossFallsOnATinyTask) {
  at::set_num_threads(1);
  torch::manual_seed(5);
  T2lOptions o;
  o.text_features = "hashed_bag";
  o.text_dim = 32;
  o.model_dim = 64;
  o.ff_dim = 128;
  o.num_layers = 2;
  o.dropout = 0.0;
  const T2lTextBackend backend(o);
  const torch::Tensor prototypes = torch::randn({8, 12});
  std::mt19937_64 rng(1);
  std::vector<std::vector<int64_t>> codes;
  std::vector<torch::Tensor> targets;
  const char* names[] = {
      "zero", "one", "two", "three", "four", "five", "six", "seven"};
  for (int s = 0; s < 16; ++s) {
    std::vector<std::string> words;
    std::vector<int64_t> ids;
    for (int k = 0; k < 4; ++k) {
      ids.push_back(static_cast<int64_t>(rng() % 8));
      words.push_back(names[ids.back()]);
    }
    codes.push_back(backend.Encode(words));
    targets.push_back(prototypes.index_select(0, torch::tensor(ids)));
  }
  std::vector<const std::vector<int64_t>*> ptrs;
  for (const auto& c : codes) ptrs.push_back(&c);
  const T2lText text = backend.Batch(ptrs, torch::kCPU);
  const torch::Tensor latents = torch::stack(targets);
  const torch::Tensor valid = torch::ones({16, 4}, torch::kBool);
  T2lModel model(o, 12);
  auto eval_loss = [&] {
    torch::NoGradGuard g;
    model->eval();
    const double v = MaskedSmoothL1(model->Predict(text, valid), latents, valid)
                         .item<double>();
    model->train();
    return v;
  };
  torch::optim::AdamW opt(model->parameters(),
                          torch::optim::AdamWOptions(1e-3));
  const double initial = eval_loss();
  double final_loss = initial;
  int step = 0;
  while (step < 1000 && final_loss > 0.05 * initial) {
    for (int k = 0; k < 50; ++k, ++step) {
      opt.zero_grad();
      model->Loss(text, latents, valid).total.backward();
      opt.step();
    }
    final_loss = eval_loss();
  }
  std::printf(
      "T2L tiny task: inference loss %.4f -> %.4f (x%.3f) in %d steps\n",
      initial,
      final_loss,
      final_loss / initial,
      step);
  EXPECT_LE(final_loss, 0.05 * initial);
}

// The loop on a synthetic set: 16 clips, batch 8 (2 steps per epoch).
struct LoopFixture {
  L2mBatch data = SyntheticBatch(16);
  L2mModel model{nullptr};
  TrainLoopSpec spec;
  int64_t steps_run = 0;
  int64_t throw_at = -1;  // simulated kill before this step

  explicit LoopFixture(int64_t steps) {
    torch::manual_seed(9);
    data = SyntheticBatch(16);
    model = L2mModel(Smoke(), 12);
    spec.name = "l2m-test";
    spec.model = model.ptr();
    spec.num_samples = 16;
    spec.batch_size = 8;
    spec.steps = steps;
    spec.seed = 11;
    spec.lr = 1e-3;
    spec.train_loss = [this](const std::vector<int64_t>& idx,
                             std::mt19937_64* rng) {
      if (steps_run == throw_at) throw std::runtime_error("killed");
      ++steps_run;
      const torch::Tensor i = torch::tensor(idx);
      L2mBatch b;
      b.latents = data.latents.index_select(0, i).contiguous();
      b.latent_valid = data.latent_valid.index_select(0, i);
      b.motion = data.motion.index_select(0, i);
      b.motion_valid = data.motion_valid.index_select(0, i);
      ApplyBlanks(
          &b.latents, b.latent_valid, torch::full({12}, -1.f), 0.2, rng);
      return model->Loss(b).total;
    };
    spec.val_loss = [this] { return InferenceLoss(model, data); };
  }
  torch::Tensor Weights() const {
    std::vector<torch::Tensor> flat;
    for (const auto& p : model->parameters()) flat.push_back(p.reshape({-1}));
    return torch::cat(flat).detach().clone();
  }
};

TEST(DualTrainLoop, DeterministicAndResumesBitForBit) {
  at::set_num_threads(1);
  const std::string dir = testing::TestDir();
  LoopFixture a(10);
  CheckpointStore store_a(dir + "/a", "key");
  const TrainLoopResult ra = RunTrainLoop(a.spec, &store_a);
  EXPECT_EQ(ra.epochs.size(), 5u);
  EXPECT_GE(ra.kept_epoch, 0);

  LoopFixture b(10);
  CheckpointStore store_b(dir + "/b", "key");
  RunTrainLoop(b.spec, &store_b);
  EXPECT_TRUE(a.Weights().equal(b.Weights())) << "two identical runs differ";

  // A run "killed" inside step 7 (checkpoint of step 6), then resumed.
  LoopFixture c(10);
  c.throw_at = 7;
  CheckpointStore store_c(dir + "/c", "key");
  EXPECT_THROW(RunTrainLoop(c.spec, &store_c), std::runtime_error);
  ASSERT_EQ(store_c.LatestStep().value_or(-1), 6);
  LoopFixture d(10);
  CheckpointStore store_d(dir + "/c", "key");
  const TrainLoopResult rd = RunTrainLoop(d.spec, &store_d);
  EXPECT_EQ(rd.resumed_from_step, 6);
  EXPECT_EQ(d.steps_run, 4);
  EXPECT_TRUE(a.Weights().equal(d.Weights())) << "resumed run differs";
  EXPECT_EQ(rd.epochs, ra.epochs);
}

}  // namespace
}  // namespace comand::torch_stages
