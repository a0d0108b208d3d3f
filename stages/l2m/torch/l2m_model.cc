#include "stages/l2m/torch/l2m_model.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <torch/nn/functional/loss.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"

namespace comand::torch_stages {

TransformerSizes SizesOf(const L2mOptions& o) {
  TransformerSizes s;
  s.model_dim = o.model_dim;
  s.ff_dim = o.ff_dim;
  s.num_layers = o.num_layers;
  s.num_heads = o.num_heads;
  s.dropout = o.dropout;
  return s;
}

L2mModelImpl::L2mModelImpl(const L2mOptions& o,
                           int64_t latent_dim_,
                           int64_t motion_dim_)
    : options(o), latent_dim(latent_dim_), motion_dim(motion_dim_) {
  const TransformerSizes s = SizesOf(o);
  latent_encoder =
      register_module("latent_encoder", FirstTokenEncoder(latent_dim, s));
  motion_encoder =
      register_module("motion_encoder", FirstTokenEncoder(motion_dim, s));
  motion_decoder =
      register_module("motion_decoder", TimeQueryDecoder(motion_dim, s));
}

L2mLosses L2mModelImpl::Loss(const L2mBatch& b) {
  namespace F = torch::nn::functional;
  const torch::Tensor z_l = latent_encoder(b.latents, b.latent_valid);
  const torch::Tensor z_m = motion_encoder(b.motion, b.motion_valid);
  L2mLosses l;
  l.latent_path = MaskedSmoothL1(
      motion_decoder(z_l, b.motion_valid), b.motion, b.motion_valid);
  l.motion_path = MaskedSmoothL1(
      motion_decoder(z_m, b.motion_valid), b.motion, b.motion_valid);
  l.similarity = F::smooth_l1_loss(z_l, z_m);
  l.total =
      l.latent_path + l.motion_path + options.similarity_weight * l.similarity;
  return l;
}

torch::Tensor L2mModelImpl::Decode(const torch::Tensor& latents,
                                   const torch::Tensor& latent_valid,
                                   const torch::Tensor& motion_valid) {
  return motion_decoder(latent_encoder(latents, latent_valid), motion_valid);
}

torch::Tensor DecodeLatents(L2mModel& model,
                            const torch::Tensor& latents,
                            int64_t frames) {
  TORCH_CHECK(latents.dim() == 2 && latents.size(1) == model->latent_dim &&
                  latents.size(0) > 0 && frames > 0,
              "DecodeLatents: expected latents [J, ",
              model->latent_dim,
              "] and frames > 0, got ",
              latents.sizes(),
              " and ",
              frames);
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  const torch::Device device = model->latent_encoder->token.device();
  const torch::Tensor l = latents.to(device, torch::kFloat32).unsqueeze(0);
  const auto bool_options = torch::TensorOptions(device).dtype(torch::kBool);
  const torch::Tensor x =
      model->Decode(l,
                    torch::ones({1, latents.size(0)}, bool_options),
                    torch::ones({1, frames}, bool_options));
  if (was_training) model->train();
  return x[0].to(torch::kCPU);
}

int64_t ApplyBlanks(torch::Tensor* latents,
                    const torch::Tensor& latent_valid,
                    const torch::Tensor& blank,
                    double p,
                    std::mt19937_64* rng) {
  TORCH_CHECK(latents->dim() == 3 && latents->device().is_cpu() &&
                  latents->is_contiguous() && latent_valid.device().is_cpu(),
              "ApplyBlanks: expected a contiguous CPU [B, J, 3C] tensor");
  const int64_t b = latents->size(0), j = latents->size(1),
                c = latents->size(2);
  const torch::Tensor valid = latent_valid.to(torch::kBool).contiguous();
  const torch::Tensor blank_cpu =
      blank.to(torch::kCPU, torch::kFloat32).contiguous();
  const bool* v = valid.data_ptr<bool>();
  const float* bl = blank_cpu.data_ptr<float>();
  float* x = latents->data_ptr<float>();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int64_t blanks = 0;
  for (int64_t s = 0; s < b; ++s) {
    std::vector<int64_t> blanked;
    int64_t kept = 0;
    for (int64_t t = 0; t < j; ++t) {
      if (!v[s * j + t]) continue;
      if (uniform(*rng) < p) {
        blanked.push_back(t);
      } else {
        ++kept;
      }
    }
    if (kept == 0 && !blanked.empty()) {
      const auto r = static_cast<size_t>(std::uniform_int_distribution<int64_t>(
          0, static_cast<int64_t>(blanked.size()) - 1)(*rng));
      blanked.erase(blanked.begin() + static_cast<std::ptrdiff_t>(r));
    }
    for (int64_t t : blanked) std::copy(bl, bl + c, x + (s * j + t) * c);
    blanks += static_cast<int64_t>(blanked.size());
  }
  return blanks;
}

Json L2mModelJson(const L2mModel& model) {
  return {{"latent_dim", model->latent_dim},
          {"motion_dim", model->motion_dim},
          {"options", model->options.ToJson()}};
}

L2mModel LoadL2mModel(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string json_path = (fs::path(dir) / "model.json").string();
  const std::string pt_path = (fs::path(dir) / "model.pt").string();
  if (!fs::exists(json_path) || !fs::exists(pt_path))
    throw InputError(dir, "l2m", "model.json or model.pt missing");
  const Json j = ReadJson(json_path);
  const Json& o = j.at("options");
  L2mOptions options;
  options.model_dim = o.at("model_dim").get<int64_t>();
  options.ff_dim = o.at("ff_dim").get<int64_t>();
  options.num_layers = o.at("num_layers").get<int64_t>();
  options.num_heads = o.at("num_heads").get<int64_t>();
  options.dropout = o.at("dropout").get<double>();
  options.similarity_weight = o.at("similarity_weight").get<double>();
  L2mModel model(options,
                 j.at("latent_dim").get<int64_t>(),
                 j.at("motion_dim").get<int64_t>());
  torch::load(model, pt_path);
  model->eval();
  return model;
}

}  // namespace comand::torch_stages
