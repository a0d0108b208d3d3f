#pragma once
// The shared transformer blocks of L2M and T2L (models.md §2, TEMOS/ACTOR):
// a sinusoidal positional encoding, the first-token encoder and the
// time-query decoder. Layout is PyTorch's sequence-first (S, B, d) inside
// the blocks; their inputs and outputs are batch-first. The encoder and
// decoder layers are libtorch's TransformerEncoderLayer /
// TransformerDecoderLayer: post-norm, LayerNorm eps 1e-5, FF = Linear →
// GELU → Dropout → Linear, no final LayerNorm, exactly PyTorch's defaults
// with activation "gelu" (checked against PyTorch 1.13 in
// tests/stages/nn/transformer_blocks_test.cc). Registered names match
// PyTorch's modules (`encoder.layers.0.self_attn.in_proj_weight`, ...),
// except the input projection, `proj` here and `proj.0` in the Python
// reference's Sequential.

#include <cstdint>

#include <torch/nn/module.h>
#include <torch/nn/modules/dropout.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/transformercoder.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

namespace comand::torch_stages {

// The sizes shared by every block of one model.
struct TransformerSizes {
  int64_t model_dim = 256;  // d
  int64_t ff_dim = 1024;
  int64_t num_layers = 6;
  int64_t num_heads = 4;
  double dropout = 0.1;
};

// pe[pos, 2i] = sin(pos·10000^(−2i/d)), pe[pos, 2i+1] = cos(…): [max_len, d]
// float32 (d even or odd; an odd d drops the last cosine column).
torch::Tensor SinusoidalTable(int64_t max_len, int64_t d);

// The PE table of max_len 5000 added to x [S, B, d] at positions
// offset … offset+S−1, then dropout. The table is not a parameter or a
// buffer (it is not saved); it follows the input's device.
class PositionalEncodingImpl : public torch::nn::Module {
 public:
  PositionalEncodingImpl(int64_t model_dim, double dropout);
  torch::Tensor forward(const torch::Tensor& x);
  // The table rows 0 … length−1 as [length, 1, d] on `device`.
  torch::Tensor Rows(int64_t length, torch::Device device);

  torch::nn::Dropout dropout{nullptr};

 private:
  torch::Tensor table_;  // [5000, 1, d]
};
TORCH_MODULE(PositionalEncoding);

// First-token encoder ("emb token", models.md §2): x [B, S, in] with a
// validity mask valid [B, S] (bool, true = a real element) →
//   h = proj(x); [token; h] at PE positions 0 … S; + PE, dropout;
//   encoder stack with src_key_padding_mask = ¬valid (the token never
//   masked); row 0 → z [B, d].
// Padded elements do not change z (the mask hides them from every key).
// Every sample needs no valid element: the token alone is a valid sequence.
class FirstTokenEncoderImpl : public torch::nn::Module {
 public:
  FirstTokenEncoderImpl(int64_t in_dim, const TransformerSizes& sizes);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);

  torch::nn::Linear proj{nullptr};  // in → d
  torch::Tensor token;              // [d], N(0, 1)
  PositionalEncoding pe{nullptr};
  torch::nn::TransformerEncoder encoder{nullptr};
};
TORCH_MODULE(FirstTokenEncoder);

// Time-query decoder (models.md §2): z [B, d] and the output mask
// valid [B, N] (bool) → y [B, N, out]:
//   queries q_t = dropout(0 + PE(t)), t = 0 … N−1; memory = z as a length-1
//   sequence; decoder stack with tgt_key_padding_mask = ¬valid and no
//   memory mask; Linear(d → out); y = 0 at padded positions.
// Every sample needs at least one valid position (a fully padded row makes
// its self-attention softmax NaN).
class TimeQueryDecoderImpl : public torch::nn::Module {
 public:
  TimeQueryDecoderImpl(int64_t out_dim, const TransformerSizes& sizes);
  torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& valid);

  PositionalEncoding pe{nullptr};
  torch::nn::TransformerDecoder decoder{nullptr};
  torch::nn::Linear out{nullptr};  // d → out
};
TORCH_MODULE(TimeQueryDecoder);

// Smooth L1 (β = 1) of pred against target, both [B, S, D], averaged over
// the valid positions (valid [B, S] bool) × D. 0 when nothing is valid.
torch::Tensor MaskedSmoothL1(const torch::Tensor& pred,
                             const torch::Tensor& target,
                             const torch::Tensor& valid);

// Number of elements of the module's parameters.
int64_t CountParameters(const torch::nn::Module& module);

}  // namespace comand::torch_stages
