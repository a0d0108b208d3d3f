#include "stages/pae/torch/pae_model.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/autograd.h>
#include <torch/serialize.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "tests/testing/test_util.h"

namespace comand::torch_stages {
namespace {

// The smoke size of models.md §7: D 67, H 8, C 4, Tw 41.
PaeOptions SmokeOptions() {
  PaeOptions options;
  options.hidden_channels = 8;
  options.latent_channels = 4;
  return options;
}

int64_t CountParameters(PeriodicAutoencoder& model) {
  int64_t n = 0;
  for (const torch::Tensor& p : model->parameters()) n += p.numel();
  return n;
}

// libtorch's SeedingFixture: every test starts from the same RNG state.
class PaeModelTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::manual_seed(0); }
};

TEST_F(PaeModelTest, FftLayerRecoversExactBinSinusoid) {
  PeriodicAutoencoder model(SmokeOptions());
  const int64_t tw = 41;
  const double a0 = 0.7, b0 = -0.25;
  const int64_t k = 3;
  const torch::Tensor i = torch::arange(tw, torch::kFloat64);
  // One phase per channel: any phase must give the same A, F, B.
  torch::Tensor z = torch::empty({2, 4, tw}, torch::kFloat64);
  for (int64_t c = 0; c < 4; ++c) {
    const double phi = 0.4 + 1.3 * static_cast<double>(c);
    z.select(1, c).copy_(
        (a0 * torch::sin(2.0 * M_PI * k * i / tw + phi) + b0).expand({2, tw}));
  }
  PaeParameters p;
  model->FftParameters(z.to(torch::kFloat32), &p);
  ASSERT_EQ(p.amplitude.sizes(), (torch::IntArrayRef{2, 4}));
  for (int64_t c = 0; c < 4; ++c) {
    EXPECT_NEAR(p.amplitude[0][c].item<float>(), a0, 1e-4) << "channel " << c;
    EXPECT_NEAR(p.frequency[0][c].item<float>(), k / 2.0, 1e-4);
    EXPECT_NEAR(p.offset[1][c].item<float>(), b0, 1e-4);
  }
}

TEST_F(PaeModelTest, PhaseLiesInHalfOpenInterval) {
  PeriodicAutoencoder model(SmokeOptions());
  torch::NoGradGuard no_grad;
  const PaeParameters p = model->Encode(torch::randn({64, 67, 41}));
  EXPECT_TRUE((p.phase > -0.5).all().item<bool>());
  EXPECT_TRUE((p.phase <= 0.5).all().item<bool>());
  // The phase actually spreads over the circle.
  EXPECT_GT((p.phase.max() - p.phase.min()).item<float>(), 0.1f);
}

TEST_F(PaeModelTest, Nominal) {
  PeriodicAutoencoder model(SmokeOptions());
  const torch::Tensor x = torch::randn({5, 67, 41});
  const PaeOutput out = model(x);
  EXPECT_EQ(out.reconstruction.sizes(), x.sizes());
  EXPECT_EQ(out.z.sizes(), (torch::IntArrayRef{5, 4, 41}));
  EXPECT_EQ(out.signal.sizes(), (torch::IntArrayRef{5, 4, 41}));
  for (const torch::Tensor* t :
       {&out.amplitude, &out.frequency, &out.offset, &out.phase}) {
    EXPECT_EQ(t->sizes(), (torch::IntArrayRef{5, 4}));
    EXPECT_EQ(t->scalar_type(), torch::kFloat32);
  }
  // F is a power-weighted mean of the bins 0.5 ... 10 Hz.
  EXPECT_TRUE((out.frequency >= 0.5 - 1e-4).all().item<bool>());
  EXPECT_TRUE((out.frequency <= 10.0 + 1e-4).all().item<bool>());
  // Encode() computes the same parameters without the decoder.
  const PaeParameters p = model->Encode(x);
  EXPECT_TRUE(torch::equal(p.amplitude, out.amplitude));
  EXPECT_TRUE(torch::equal(p.phase, out.phase));
  EXPECT_EQ(NonPhasicLatent(p).sizes(), (torch::IntArrayRef{5, 12}));
  // The signal is the sinusoid of the parameters at t = -1 ... 1 s.
  const double t0 = -1.0;
  const torch::Tensor s0 =
      out.amplitude *
          torch::sin(2.0 * M_PI * (out.frequency * t0 + out.phase)) +
      out.offset;
  EXPECT_TRUE(torch::allclose(out.signal.select(-1, 0), s0, 1e-5, 1e-5));
}

// forward() runs its convolutions in a faster equivalent form on the CPU
// (channels-last conv2d): it must compute the same network as the Conv1d
// modules themselves, values and gradients.
TEST_F(PaeModelTest, MatchesPlainConv1dNetwork) {
  PeriodicAutoencoder model(SmokeOptions());
  const torch::Tensor x = torch::randn({6, 67, 41});
  const PaeOutput out = model(x);
  const torch::Tensor z = model->encoder_conv2(
      torch::elu(model->encoder_norm(model->encoder_conv1(x))));
  PaeParameters p;
  model->FftParameters(z, &p);
  p.phase = model->Phase(z);
  const torch::Tensor reconstruction = model->decoder_conv2(torch::elu(
      model->decoder_norm(model->decoder_conv1(model->Sinusoid(p)))));
  EXPECT_LT((out.z - z).abs().max().item<float>(), 1e-5f);
  EXPECT_LT((out.phase - p.phase).abs().max().item<float>(), 1e-5f);
  // The decoder's LayerNorm amplifies float32 rounding of the sinusoid.
  EXPECT_TRUE(torch::allclose(out.reconstruction, reconstruction, 1e-3, 1e-4));

  const std::vector<torch::Tensor> parameters = model->parameters();
  const auto fast = torch::autograd::grad(
      {torch::mse_loss(out.reconstruction, x)}, parameters);
  const auto plain =
      torch::autograd::grad({torch::mse_loss(reconstruction, x)}, parameters);
  for (size_t i = 0; i < parameters.size(); ++i) {
    const double scale = plain[i].abs().max().item<double>();
    // + 1e-6: the biases of e1 and d1 get rounding-level gradients only,
    // as the LayerNorm over time after them cancels a constant shift.
    EXPECT_LT((fast[i] - plain[i]).abs().max().item<double>(),
              1e-3 * scale + 1e-6)
        << "parameter " << i;
  }
}

TEST_F(PaeModelTest, ParameterCountsMatchSpec) {
  PeriodicAutoencoder paper(PaeOptions{});
  EXPECT_EQ(CountParameters(paper), 136255);
  PeriodicAutoencoder smoke(SmokeOptions());
  EXPECT_EQ(CountParameters(smoke), 47163);
}

TEST_F(PaeModelTest, ThrowsOnBadInputShape) {
  PeriodicAutoencoder model(SmokeOptions());
  EXPECT_THROW(model(torch::randn({2, 7, 41})), c10::Error);
  EXPECT_THROW(model(torch::randn({2, 67, 40})), c10::Error);
  EXPECT_THROW(model(torch::randn({67, 41})), c10::Error);
  EXPECT_THROW(model->Encode(torch::randn({2, 66, 41})), c10::Error);
  try {
    model(torch::randn({2, 7, 41}));
  } catch (const c10::Error& e) {
    const std::string what = e.what_without_backtrace();
    EXPECT_NE(what.find("PeriodicAutoencoder"), std::string::npos) << what;
    EXPECT_NE(what.find("[B, 67, 41]"), std::string::npos) << what;
    EXPECT_NE(what.find("[2, 7, 41]"), std::string::npos) << what;
  }
}

TEST_F(PaeModelTest, GradientsReachEveryParameter) {
  PeriodicAutoencoder model(SmokeOptions());
  const torch::Tensor x = torch::randn({8, 67, 41});
  const PaeOutput out = model(x);
  torch::mse_loss(out.reconstruction, x).backward();
  for (const auto& item : model->named_parameters()) {
    const torch::Tensor& g = item.value().grad();
    ASSERT_TRUE(g.defined()) << item.key();
    EXPECT_TRUE(torch::isfinite(g).all().item<bool>()) << item.key();
    // The LayerNorm over time after e1 and d1 cancels their biases: their
    // gradient is zero up to rounding (the parameter count keeps them).
    if (item.key() == "encoder_conv1.bias" ||
        item.key() == "decoder_conv1.bias") {
      EXPECT_LT(g.abs().max().item<double>(), 1e-6) << item.key();
    } else {
      EXPECT_GT(g.abs().sum().item<double>(), 0.0) << item.key();
    }
  }
}

TEST_F(PaeModelTest, SaveLoadRoundTripIsBitExact) {
  const std::string path = testing::TestDir() + "/pae.pt";
  PeriodicAutoencoder model(SmokeOptions());
  torch::save(model, path);
  torch::manual_seed(1);  // a different initialisation
  PeriodicAutoencoder loaded(SmokeOptions());
  torch::load(loaded, path);
  const torch::Tensor x = torch::randn({4, 67, 41});
  torch::NoGradGuard no_grad;
  const PaeOutput a = model(x);
  const PaeOutput b = loaded(x);
  EXPECT_TRUE(torch::equal(a.reconstruction, b.reconstruction));
  EXPECT_TRUE(torch::equal(a.phase, b.phase));
  EXPECT_TRUE(torch::equal(a.frequency, b.frequency));
}

TEST(PaeOptions, DefaultsPass) {
  EXPECT_NO_THROW(PaeOptions{}.Check(ConfigNode::Detached("test", "pae")));
  EXPECT_NO_THROW(SmokeOptions().Check(ConfigNode::Detached("test", "pae")));
}

TEST(PaeOptions, RejectsEvenWindowLength) {
  PaeOptions options;
  options.window_length = 40;
  try {
    options.Check(ConfigNode::Detached("test", "pae"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pae.window_length");
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos);
  }
}

TEST(PaeOptions, RejectsNonPositiveSizes) {
  const ConfigNode node = ConfigNode::Detached("test", "pae");
  for (const char* key :
       {"hidden_channels", "latent_channels", "batch_size", "epochs"}) {
    PaeOptions options;
    if (std::string(key) == "hidden_channels") options.hidden_channels = 0;
    if (std::string(key) == "latent_channels") options.latent_channels = -1;
    if (std::string(key) == "batch_size") options.batch_size = 0;
    if (std::string(key) == "epochs") options.epochs = 0;
    try {
      options.Check(node);
      ADD_FAILURE() << key << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), std::string("pae.") + key);
    }
  }
  PaeOptions steps_budget;  // epochs are ignored when steps > 0
  steps_budget.epochs = 0;
  steps_budget.steps = 300;
  EXPECT_NO_THROW(steps_budget.Check(node));
  PaeOptions bad_lr;
  bad_lr.lr_min = 1e-3;  // above lr
  EXPECT_THROW(bad_lr.Check(node), InputError);
}

TEST(PaeOptions, ReadsKeysAndRejectsUnknown) {
  const Config config = Config::FromString(
      "smoke.yaml",
      "pae:\n  hidden_channels: 8\n  latent_channels: 4\n  steps: 300\n"
      "  lr: 1.0e-3\n");
  const PaeOptions options = ReadPaeOptions(config.Section("pae"));
  EXPECT_EQ(options.hidden_channels, 8);
  EXPECT_EQ(options.latent_channels, 4);
  EXPECT_EQ(options.steps, 300);
  EXPECT_DOUBLE_EQ(options.lr, 1e-3);
  EXPECT_EQ(options.window_length, 41);
  const Config typo = Config::FromString("bad.yaml", "pae:\n  lattent: 4\n");
  EXPECT_THROW(ReadPaeOptions(typo.Section("pae")), InputError);
  const Config even =
      Config::FromString("bad.yaml", "pae:\n  window_length: 40\n");
  EXPECT_THROW(ReadPaeOptions(even.Section("pae")), InputError);
}

}  // namespace
}  // namespace comand::torch_stages
