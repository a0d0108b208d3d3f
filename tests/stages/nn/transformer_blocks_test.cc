// The shared transformer blocks (models.md §2): the same weights as the
// PyTorch reference (bench/pae_reference.py, run through
// transformer_reference.py) give the same outputs, masks hide padding, and
// the parameter counts of models.md §2, §3, §4 and §7.

#include "stages/nn/transformer_blocks.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <ATen/Parallel.h>
#include <gtest/gtest.h>

#include "stages/l2m/torch/l2m_model.h"
#include "stages/t2l/torch/t2l_model.h"
#include "tests/testing/test_util.h"

namespace comand::torch_stages {
namespace {
namespace fs = std::filesystem;

// Reads the named-tensor file of transformer_reference.py.
std::map<std::string, torch::Tensor> ReadTensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, torch::Tensor> out;
  uint32_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 4);
  for (uint32_t i = 0; i < count && in; ++i) {
    uint32_t len = 0, ndim = 0;
    in.read(reinterpret_cast<char*>(&len), 4);
    std::string name(len, '\0');
    in.read(name.data(), len);
    in.read(reinterpret_cast<char*>(&ndim), 4);
    std::vector<int64_t> dims(ndim);
    in.read(reinterpret_cast<char*>(dims.data()), 8 * ndim);
    torch::Tensor t = torch::empty(dims, torch::kFloat32);
    in.read(reinterpret_cast<char*>(t.data_ptr<float>()),
            static_cast<std::streamsize>(4 * t.numel()));
    out[name] = t;
  }
  return out;
}

// Copies the reference weights `prefix`.* into `module` (PyTorch's
// "proj.0" is "proj" here); every parameter must be found.
void LoadReference(const std::map<std::string, torch::Tensor>& ref,
                   const std::string& prefix,
                   torch::nn::Module* module) {
  torch::NoGradGuard no_grad;
  for (auto& p : module->named_parameters()) {
    std::string name = p.key();
    if (name.rfind("proj.", 0) == 0) name = "proj.0." + name.substr(5);
    const auto it = ref.find(prefix + name);
    ASSERT_NE(it, ref.end()) << "no reference weight for " << p.key();
    ASSERT_EQ(it->second.sizes(), p.value().sizes()) << p.key();
    p.value().copy_(it->second);
  }
}

TransformerSizes Tiny() {
  TransformerSizes s;
  s.model_dim = 32;
  s.ff_dim = 64;
  s.num_layers = 2;
  s.num_heads = 4;
  return s;
}

TEST(TransformerBlocks, MatchPyTorchWithTheSameWeights) {
  const std::string reference = testing::SharedPath("bench/pae_reference.py");
  const std::string script =
      testing::SourceDir() + "/tests/stages/nn/transformer_reference.py";
  if (!fs::exists(reference) || !fs::exists("/usr/bin/python3"))
    GTEST_SKIP() << "needs /usr/bin/python3 and " << reference;
  const std::string out = testing::TestDir() + "/reference.bin";
  const std::string cmd =
      "/usr/bin/python3 " + script + " " + reference + " " + out + " 2>&1";
  if (std::system(cmd.c_str()) != 0)
    GTEST_SKIP() << "the PyTorch reference did not run (python3-torch?)";
  const auto ref = ReadTensors(out);
  ASSERT_TRUE(ref.count("dec_out"));

  torch::manual_seed(1);
  FirstTokenEncoder encoder(12, Tiny());
  TimeQueryDecoder decoder(67, Tiny());
  LoadReference(ref, "enc.", encoder.ptr().get());
  LoadReference(ref, "dec.", decoder.ptr().get());
  encoder->eval();
  decoder->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor z =
      encoder(ref.at("x"), ref.at("x_valid").to(torch::kBool));
  const torch::Tensor y =
      decoder(ref.at("enc_out"), ref.at("y_valid").to(torch::kBool));
  const double enc_diff = (z - ref.at("enc_out")).abs().max().item<double>();
  const double dec_diff = (y - ref.at("dec_out")).abs().max().item<double>();
  const double pe_diff =
      (SinusoidalTable(64, 32) - ref.at("pe_table")).abs().max().item<double>();
  std::printf("max |C++ - PyTorch|: encoder %.3g, decoder %.3g, PE %.3g\n",
              enc_diff,
              dec_diff,
              pe_diff);
  EXPECT_LT(enc_diff, 1e-5);
  EXPECT_LT(dec_diff, 1e-5);
  EXPECT_LT(pe_diff, 1e-6);
  // The decoder's own output from the C++ encoder's z: the whole chain.
  EXPECT_LT((decoder(z, ref.at("y_valid").to(torch::kBool)) - ref.at("dec_out"))
                .abs()
                .max()
                .item<double>(),
            1e-5);
}

TEST(TransformerBlocks, PositionalTableValues) {
  const torch::Tensor pe = SinusoidalTable(10, 6);
  EXPECT_FLOAT_EQ(pe[0][0].item<float>(), 0.f);
  EXPECT_FLOAT_EQ(pe[0][1].item<float>(), 1.f);
  EXPECT_NEAR(pe[3][0].item<float>(), std::sin(3.0), 1e-6);
  EXPECT_NEAR(
      pe[3][3].item<float>(), std::cos(3.0 * std::pow(1e4, -2.0 / 6)), 1e-6);
  EXPECT_EQ(SinusoidalTable(4, 5).size(1), 5);  // odd width
}

TEST(TransformerBlocks, PaddingDoesNotChangeValidOutputs) {
  torch::manual_seed(2);
  FirstTokenEncoder encoder(12, Tiny());
  TimeQueryDecoder decoder(67, Tiny());
  encoder->eval();
  decoder->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 6, 12});
  torch::Tensor valid = torch::ones({2, 6}, torch::kBool);
  valid[1].slice(0, 3).fill_(false);
  const torch::Tensor z = encoder(x, valid);
  // Other values at the padded positions: same z.
  torch::Tensor x2 = x.clone();
  x2[1].slice(0, 3).normal_();
  EXPECT_LT((encoder(x2, valid) - z).abs().max().item<double>(), 1e-6);
  // The short sample alone, unpadded: same z.
  const torch::Tensor alone = encoder(x[1].slice(0, 0, 3).unsqueeze(0),
                                      torch::ones({1, 3}, torch::kBool));
  EXPECT_LT((alone[0] - z[1]).abs().max().item<double>(), 1e-5);

  torch::Tensor out_valid = torch::ones({2, 9}, torch::kBool);
  out_valid[0].slice(0, 4).fill_(false);
  const torch::Tensor y = decoder(z, out_valid);
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{2, 9, 67}));
  EXPECT_EQ(y[0].slice(0, 4).abs().max().item<float>(), 0.f);
  EXPECT_GT(y[0].slice(0, 0, 4).abs().max().item<float>(), 0.f);
  const torch::Tensor short_y =
      decoder(z.slice(0, 0, 1), torch::ones({1, 4}, torch::kBool));
  EXPECT_LT((short_y[0] - y[0].slice(0, 0, 4)).abs().max().item<double>(),
            1e-5);
}

TEST(TransformerBlocks, MaskedSmoothL1AveragesValidElements) {
  const torch::Tensor pred = torch::zeros({1, 3, 2});
  torch::Tensor target = torch::full({1, 3, 2}, 0.5);
  target[0][2].fill_(100.f);  // padding: ignored
  torch::Tensor valid = torch::tensor({true, true, false}).view({1, 3});
  EXPECT_NEAR(MaskedSmoothL1(pred, target, valid).item<float>(), 0.125, 1e-7);
}

TEST(TransformerBlocks, LayerParameterCountsAtPaperSize) {
  TransformerSizes paper;  // d 256, ff 1024, 6 layers
  paper.num_layers = 1;
  FirstTokenEncoder encoder(24, paper);
  TimeQueryDecoder decoder(67, paper);
  EXPECT_EQ(CountParameters(*encoder->encoder), 789760);
  EXPECT_EQ(CountParameters(*decoder->decoder), 1053440);
}

L2mOptions L2mSize(int64_t d, int64_t ff, int64_t layers) {
  L2mOptions o;
  o.model_dim = d;
  o.ff_dim = ff;
  o.num_layers = layers;
  return o;
}

TEST(TransformerBlocks, L2mParameterCountsMatchModelsMd) {
  const L2mModel paper(L2mSize(256, 1024, 6), 24);
  EXPECT_EQ(CountParameters(*paper->latent_encoder), 4745216);
  EXPECT_EQ(CountParameters(*paper->motion_encoder), 4756224);
  EXPECT_EQ(CountParameters(*paper->motion_decoder), 6337859);
  EXPECT_EQ(CountParameters(*paper), 15839299);
  EXPECT_EQ(CountParameters(*L2mModel(L2mSize(128, 256, 3), 24)), 1412035);
  EXPECT_EQ(CountParameters(*L2mModel(L2mSize(64, 128, 2), 12)), 244035);
}

TEST(TransformerBlocks, T2lParameterCountsMatchModelsMd) {
  T2lOptions o;  // word vectors, 100-d
  EXPECT_EQ(CountParameters(*T2lModel(o, 24)), 15836696);
  o.text_dim = 768;
  EXPECT_EQ(CountParameters(*T2lModel(o, 24)), 16007704);
  o.text_dim = 100;
  o.model_dim = 128;
  o.ff_dim = 256;
  o.num_layers = 3;
  EXPECT_EQ(CountParameters(*T2lModel(o, 24)), 1410712);
  o.model_dim = 64;
  o.ff_dim = 128;
  o.num_layers = 2;
  EXPECT_EQ(CountParameters(*T2lModel(o, 12)), 242572);
  o.text_features = "hashed_bag";
  EXPECT_EQ(CountParameters(*T2lModel(o, 12)), 242572 + 4098 * 100);
}

}  // namespace
}  // namespace comand::torch_stages
