#pragma once
// The Latent-to-Motion regressor (L2M, models.md §3): a TEMOS dual encoder
// whose text encoder is a latent-sequence encoder.
//
//   E_lat: first-token encoder over J latents l̃ [B, J, 3C] (normalised,
//          blanks are the raw-zero vector −μ/σ, models.md §1.4)
//   E_mot: first-token encoder over N motion frames x̃ [B, N, 67] (training)
//   D_mot: time-query decoder, N queries → [B, N, 67], shared by both paths
//
// Training loss: SL1(D(E_lat), x̃) + SL1(D(E_mot), x̃) + w·SL1(z_L, z_M), the
// reconstruction terms masked means over valid frames × 67, the similarity
// a plain mean over B × d (w = 1e-5). Inference: x̂ = D(E_lat(l̃), N).
//
// Parameter counts (3C = 24, out 67): 15,839,299 at d 256 / ff 1024 /
// 6 layers; 1,412,035 at 128 / 256 / 3; 244,035 at 64 / 128 / 2 with 3C 12.

#include <cstdint>
#include <random>
#include <string>

#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

#include "pipeline/core/json_io.h"
#include "stages/l2m/l2m_options.h"
#include "stages/nn/transformer_blocks.h"

namespace comand::torch_stages {

using stages::L2mOptions;

// The transformer sizes of an L2mOptions.
TransformerSizes SizesOf(const L2mOptions& options);

// One padded batch (all on one device). Masks are bool, true = valid.
struct L2mBatch {
  torch::Tensor latents;       // [B, J, 3C] f32, normalised, zero padding
  torch::Tensor latent_valid;  // [B, J]
  torch::Tensor motion;        // [B, N, 67] f32, normalised, zero padding
  torch::Tensor motion_valid;  // [B, N]
};

// The terms of the training loss; each a 0-dim tensor (total with grad).
struct L2mLosses {
  torch::Tensor total;
  torch::Tensor latent_path;  // SL1(D(E_lat), x̃), masked
  torch::Tensor motion_path;  // SL1(D(E_mot), x̃), masked
  torch::Tensor similarity;   // SL1(z_L, z_M), plain mean
};

class L2mModelImpl : public torch::nn::Module {
 public:
  // Draws the initial weights from torch's global RNG.
  L2mModelImpl(const L2mOptions& options,
               int64_t latent_dim,
               int64_t motion_dim = 67);

  L2mLosses Loss(const L2mBatch& batch);
  // The inference path, D(E_lat(latents), motion_valid): [B, N, 67].
  torch::Tensor Decode(const torch::Tensor& latents,
                       const torch::Tensor& latent_valid,
                       const torch::Tensor& motion_valid);

  const L2mOptions options;
  const int64_t latent_dim, motion_dim;
  FirstTokenEncoder latent_encoder{nullptr};  // E_lat
  FirstTokenEncoder motion_encoder{nullptr};  // E_mot
  TimeQueryDecoder motion_decoder{nullptr};   // D_mot
};
TORCH_MODULE(L2mModel);

// Blank augmentation (models.md §3): each valid latent of each sample is
// replaced by `blank` [3C] with probability p, keeping at least one
// non-blank latent per sample (one of the blanked, chosen uniformly, is
// restored). latents [B, J, 3C] is changed in place (CPU tensor); returns the
// number of blanks. Draws from *rng only.
int64_t ApplyBlanks(torch::Tensor* latents,
                    const torch::Tensor& latent_valid,
                    const torch::Tensor& blank,
                    double p,
                    std::mt19937_64* rng);

// Inference for generate/compose: latents [J, 3C] normalised (blanks as
// −μ/σ) → the normalised motion features [N, 67] of `frames` frames, in eval
// mode without gradients (the model's mode is restored). On the model's
// device; the result is on the CPU.
torch::Tensor DecodeLatents(L2mModel& model,
                            const torch::Tensor& latents,
                            int64_t frames);

// The sizes a saved model needs to be rebuilt (l2m/model.json).
Json L2mModelJson(const L2mModel& model);
// Rebuilds the model of <dir>/model.json and loads <dir>/model.pt (eval
// mode, on the CPU). Throws InputError when a file is missing or does not
// match.
L2mModel LoadL2mModel(const std::string& dir);

}  // namespace comand::torch_stages
