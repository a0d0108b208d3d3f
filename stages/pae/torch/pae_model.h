#pragma once
// The Periodic Autoencoder (PAE, DeepPhase; models.md §1): a convolutional
// encoder maps a motion window to C latent curves, an FFT layer reads each
// curve's amplitude A, frequency F and offset B, a per-channel Linear reads
// its phase P, and a convolutional decoder reconstructs the window from the
// sinusoids A·sin(2π(F·t + P)) + B. COMAND keeps l = [A, F, B] per window.
//
// All tensors are float32 and row-major; shapes use B batch, D input
// channels, H hidden channels, C latent channels, Tw window frames.

#include <cstdint>

#include <torch/nn/module.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

#include "stages/pae/pae_options.h"

namespace comand::torch_stages {

// Sizes and training settings of the PAE (config section `pae`, models.md
// §1.3, §1.4, §7): the struct, its Check() and ReadPaeOptions() live in
// stages/pae/pae_options.h, outside libtorch, so that config validation and
// `comand status` never load it. The fields used here: input_channels (D),
// hidden_channels (H), latent_channels (C), window_length (Tw, odd),
// window_seconds (t spans ±window_seconds/2, bins f_k = k / window_seconds
// Hz) and the training fields batch_size, epochs, steps, lr, lr_min and
// weight_decay (pae_train.h).
using stages::PaeOptions;
using stages::ReadPaeOptions;

// The per-window parameters of the latent curves, each [B, C] float32:
// amplitude A (units of z), frequency F in Hz (1/window_seconds ... ⌊Tw/2⌋ /
// window_seconds), offset B (mean of z over the window) and phase P in
// turns, in (−0.5, 0.5].
struct PaeParameters {
  torch::Tensor amplitude;  // A [B, C]
  torch::Tensor frequency;  // F [B, C], Hz
  torch::Tensor offset;     // B [B, C]
  torch::Tensor phase;      // P [B, C], turns
};

// Everything the forward pass computes.
struct PaeOutput {
  torch::Tensor reconstruction;  // [B, D, Tw]: the decoded window
  torch::Tensor z;               // [B, C, Tw]: latent curves (encoder output)
  torch::Tensor signal;          // [B, C, Tw]: A·sin(2π(F·t + P)) + B
  torch::Tensor amplitude;       // A [B, C]
  torch::Tensor frequency;       // F [B, C], Hz
  torch::Tensor offset;          // B [B, C]
  torch::Tensor phase;           // P [B, C], turns in (−0.5, 0.5]
};

// The COMAND latent vector l = concat(A, F, B): [B, 3C] (models.md §1.4).
torch::Tensor NonPhasicLatent(const PaeParameters& parameters);

// The network of models.md §1.1 (latest DeepPhase revision):
//   x [B, D, Tw] -> conv D→H -> LayerNorm(Tw) -> ELU -> conv H→C = z
//   z -> FFT layer (A, F, B) and phase Linear (P) -> sinusoid [B, C, Tw]
//   -> conv C→H -> LayerNorm(Tw) -> ELU -> conv H→D = reconstruction.
// Every conv has kernel Tw, stride 1, padding (Tw−1)/2 and bias. The phase
// layer is C independent Linear(Tw → 2), stored as one batched weight
// [C, 2, Tw] and bias [C, 2]. Parameter count: 136,255 for D 67, H 22, C 8,
// Tw 41; 47,163 for H 8, C 4. The module has no dropout or batch norm, so
// train and eval modes compute the same thing.
//
// On the CPU each conv runs as the equivalent conv2d over [B, C, 1, Tw] in
// the channels-last layout (oneDNN's fast kernels for it; the weights stay
// the Conv1d modules' [out, in, Tw]). So reconstruction, z and the hidden
// activations come back as [B, *, Tw] views with channels-last strides:
// same values, .contiguous() gives a packed copy. The [B, C] parameters
// are contiguous.
class PeriodicAutoencoderImpl : public torch::nn::Module {
 public:
  // Registers the submodules; options must pass Check(). Initialisation
  // follows PyTorch's defaults (conv: Kaiming-uniform; LayerNorm: 1 and 0;
  // phase: U(±1/sqrt(Tw)), like nn::Linear), drawn from torch's global RNG.
  explicit PeriodicAutoencoderImpl(const PaeOptions& options);

  // The full pass. x: [B, D, Tw] float32 (TORCH_CHECKs the shape).
  PaeOutput forward(const torch::Tensor& x);

  // The parameters only (no decoder): x [B, D, Tw] -> A, F, B, P [B, C].
  // Run it under torch::NoGradGuard for inference.
  PaeParameters Encode(const torch::Tensor& x);

  // The encoder alone: x [B, D, Tw] -> z [B, C, Tw].
  torch::Tensor EncodeCurves(const torch::Tensor& x);

  // The FFT parameter layer (models.md §1.2) on latent curves z [B, C, Tw]:
  // fills amplitude, frequency and offset of *out (each [B, C]). With the
  // power P_k = Re²+Im² of bins k = 1..⌊Tw/2⌋ and ε = 1e-8:
  //   F = Σ f_k P_k / (Σ P_k + ε),  A = 2 sqrt(Σ P_k + ε) / Tw,
  //   B = Re(Z_0) / Tw,  f_k = k / window_seconds.
  void FftParameters(const torch::Tensor& z, PaeParameters* out) const;

  // The phase layer on z [B, C, Tw]: P = atan2(s_y, s_x) / 2π, [B, C].
  torch::Tensor Phase(const torch::Tensor& z) const;

  // The sinusoid A·sin(2π(F·t + P)) + B, [B, C, Tw], from [B, C] inputs.
  torch::Tensor Sinusoid(const PaeParameters& parameters) const;

  const PaeOptions options;

  // Registered names are checkpoint keys: renaming breaks saved models.
  torch::nn::Conv1d encoder_conv1{nullptr};    // D -> H
  torch::nn::LayerNorm encoder_norm{nullptr};  // over time, [Tw]
  torch::nn::Conv1d encoder_conv2{nullptr};    // H -> C
  torch::Tensor phase_weight;                  // [C, 2, Tw]
  torch::Tensor phase_bias;                    // [C, 2]
  torch::nn::Conv1d decoder_conv1{nullptr};    // C -> H
  torch::nn::LayerNorm decoder_norm{nullptr};  // over time, [Tw]
  torch::nn::Conv1d decoder_conv2{nullptr};    // H -> D

 private:
  // e1..e4 without the shape check: x [B, D, Tw] -> z [B, C, Tw].
  torch::Tensor Encoder(const torch::Tensor& x);
  // TORCH_CHECKs x against [B, D, Tw] float32 (`what` names the caller).
  void CheckInput(const torch::Tensor& x, const char* what) const;

  // Buffers "time_axis" [Tw], seconds: linspace(−ws/2, ws/2, Tw), and
  // "bin_hz" [⌊Tw/2⌋], Hz: k / ws for k = 1..⌊Tw/2⌋ (ws = window_seconds).
  torch::Tensor time_axis_;
  torch::Tensor bin_hz_;
};
TORCH_MODULE(PeriodicAutoencoder);

}  // namespace comand::torch_stages
