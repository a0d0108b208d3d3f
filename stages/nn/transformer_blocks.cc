#include "stages/nn/transformer_blocks.h"

#include <cmath>

#include <torch/nn/functional/loss.h>
#include <torch/nn/modules/transformerlayer.h>

namespace comand::torch_stages {
namespace {

constexpr int64_t kMaxLength = 5000;

}  // namespace

torch::Tensor SinusoidalTable(int64_t max_len, int64_t d) {
  const torch::Tensor pos =
      torch::arange(max_len, torch::kFloat32).unsqueeze(1);  // [L, 1]
  // The reference's exp(2i · (−ln 10000 / d)), computed in float32 like it.
  const torch::Tensor div =
      torch::exp(torch::arange(0, d, 2, torch::kFloat32) *
                 static_cast<float>(-std::log(10000.0) / d));
  torch::Tensor pe = torch::zeros({max_len, d});
  const torch::Tensor arg = pos * div;  // [L, ceil(d/2)]
  pe.slice(1, 0, d, 2).copy_(torch::sin(arg));
  pe.slice(1, 1, d, 2).copy_(torch::cos(arg).slice(1, 0, d / 2));
  return pe;
}

PositionalEncodingImpl::PositionalEncodingImpl(int64_t model_dim,
                                               double dropout_p)
    : dropout(register_module("dropout", torch::nn::Dropout(dropout_p))),
      table_(SinusoidalTable(kMaxLength, model_dim).unsqueeze(1)) {}

torch::Tensor PositionalEncodingImpl::Rows(int64_t length,
                                           torch::Device device) {
  TORCH_CHECK(length <= kMaxLength,
              "PositionalEncoding: sequence of ",
              length,
              " beyond the table's ",
              kMaxLength);
  if (table_.device() != device) table_ = table_.to(device);
  return table_.slice(0, 0, length);
}

torch::Tensor PositionalEncodingImpl::forward(const torch::Tensor& x) {
  return dropout(x + Rows(x.size(0), x.device()));
}

FirstTokenEncoderImpl::FirstTokenEncoderImpl(int64_t in_dim,
                                             const TransformerSizes& sizes) {
  proj = register_module("proj", torch::nn::Linear(in_dim, sizes.model_dim));
  token = register_parameter("token", torch::randn({sizes.model_dim}));
  pe =
      register_module("pe", PositionalEncoding(sizes.model_dim, sizes.dropout));
  torch::nn::TransformerEncoderLayer layer(
      torch::nn::TransformerEncoderLayerOptions(sizes.model_dim,
                                                sizes.num_heads)
          .dim_feedforward(sizes.ff_dim)
          .dropout(sizes.dropout)
          .activation(torch::kGELU));
  encoder = register_module(
      "encoder",
      torch::nn::TransformerEncoder(
          torch::nn::TransformerEncoderOptions(layer, sizes.num_layers)));
}

torch::Tensor FirstTokenEncoderImpl::forward(const torch::Tensor& x,
                                             const torch::Tensor& valid) {
  TORCH_CHECK(x.dim() == 3 && valid.dim() == 2 && valid.size(0) == x.size(0) &&
                  valid.size(1) == x.size(1),
              "FirstTokenEncoder: expected x [B, S, in] and valid [B, S], got ",
              x.sizes(),
              " and ",
              valid.sizes());
  const int64_t b = x.size(0);
  const torch::Tensor h = proj(x).transpose(0, 1);  // [S, B, d]
  const torch::Tensor seq =
      torch::cat({token.view({1, 1, -1}).expand({1, b, token.size(0)}), h}, 0);
  const torch::Tensor pad =
      torch::cat({torch::zeros({b, 1}, valid.options().dtype(torch::kBool)),
                  valid.to(torch::kBool).logical_not()},
                 1);
  return encoder->forward(pe(seq),
                          /*src_mask=*/torch::Tensor(),
                          /*src_key_padding_mask=*/pad)[0];
}

TimeQueryDecoderImpl::TimeQueryDecoderImpl(int64_t out_dim,
                                           const TransformerSizes& sizes) {
  pe =
      register_module("pe", PositionalEncoding(sizes.model_dim, sizes.dropout));
  torch::nn::TransformerDecoderLayer layer(
      torch::nn::TransformerDecoderLayerOptions(sizes.model_dim,
                                                sizes.num_heads)
          .dim_feedforward(sizes.ff_dim)
          .dropout(sizes.dropout)
          .activation(torch::kGELU));
  decoder = register_module(
      "decoder",
      torch::nn::TransformerDecoder(
          torch::nn::TransformerDecoderOptions(layer, sizes.num_layers)));
  out = register_module("out", torch::nn::Linear(sizes.model_dim, out_dim));
}

torch::Tensor TimeQueryDecoderImpl::forward(const torch::Tensor& z,
                                            const torch::Tensor& valid) {
  TORCH_CHECK(z.dim() == 2 && valid.dim() == 2 && valid.size(0) == z.size(0),
              "TimeQueryDecoder: expected z [B, d] and valid [B, N], got ",
              z.sizes(),
              " and ",
              valid.sizes());
  const int64_t b = valid.size(0), n = valid.size(1);
  const torch::Tensor queries =
      pe->dropout(pe->Rows(n, z.device()).expand({n, b, z.size(1)}));
  const torch::Tensor keep = valid.to(torch::kBool);
  const torch::Tensor h =
      decoder->forward(queries,
                       z.unsqueeze(0),
                       /*tgt_mask=*/torch::Tensor(),
                       /*memory_mask=*/torch::Tensor(),
                       /*tgt_key_padding_mask=*/keep.logical_not(),
                       /*memory_key_padding_mask=*/torch::Tensor());
  const torch::Tensor y = out(h).transpose(0, 1);  // [B, N, out]
  return y * keep.unsqueeze(2).to(y.dtype());
}

torch::Tensor MaskedSmoothL1(const torch::Tensor& pred,
                             const torch::Tensor& target,
                             const torch::Tensor& valid) {
  namespace F = torch::nn::functional;
  const torch::Tensor per = F::smooth_l1_loss(
      pred, target, F::SmoothL1LossFuncOptions().reduction(torch::kNone));
  const torch::Tensor w = valid.to(pred.dtype()).unsqueeze(2);
  const torch::Tensor count = w.sum() * pred.size(2);
  return (per * w).sum() / count.clamp_min(1.0);
}

int64_t CountParameters(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace comand::torch_stages
