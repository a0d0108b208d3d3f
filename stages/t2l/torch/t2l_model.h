#pragma once
// The Text-to-Latent dual encoder (T2L, models.md §4) and its text-feature
// backends.
//
//   E_txt:  per-token text features [B, L, text_dim] → Linear(text_dim → d)
//           + first-token encoder → z_T
//   E_lat': first-token encoder over the ground-truth latents l̃ [B, J, 3C]
//           → z_L (a separate instance from L2M's E_lat)
//   D_lat:  time-query decoder, J queries → [B, J, 3C] normalised latents
//
// Loss: SL1(D(z_T), l̃) + SL1(D(z_L), l̃) + w·SL1(z_T, z_L), the
// reconstructions masked means over valid latents × 3C (w = 1e-5).
// Inference: l̂ = D(E_txt(text), J).
//
// Backends (t2l.text_features): "word_vectors", the 100-d vector of each
// caption token (the words of its word/POS tokens, in order; unknown words
// → "unk"; no sos/eos), and "hashed_bag", learned embeddings [buckets + 2,
// text_dim] of FNV-1a-hashed lower-cased whitespace words bracketed by
// learned [CLS] (row buckets) and [SEP] (row buckets + 1), for tests without
// the table. Parameters with word vectors (3C 24): 15,836,696 at d 256;
// 1,410,712 at 128 / 256 / 3; 242,572 at 64 / 128 / 2 with 3C 12. The
// hashed bag adds (buckets + 2) · text_dim.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

#include "pipeline/core/json_io.h"
#include "pipeline/core/text/word_vectors.h"
#include "stages/ingest/motion_store.h"
#include "stages/nn/transformer_blocks.h"
#include "stages/t2l/t2l_options.h"

namespace comand::torch_stages {

using stages::T2lOptions;

// A padded batch of captions, as the model reads it. Exactly one of
// `features` (word vectors, [B, L, text_dim] f32) and `ids` (hashed bag,
// [B, L] i64) is defined; valid [B, L] bool.
struct T2lText {
  torch::Tensor features;
  torch::Tensor ids;
  torch::Tensor valid;
};

// Caption → token codes → padded batches. For word vectors it owns the
// table (loaded from `word_vectors_path`, the default cache path when
// empty); the hashed bag needs nothing.
class T2lTextBackend {
 public:
  explicit T2lTextBackend(const T2lOptions& options,
                          const std::string& word_vectors_path = "");

  // The words of a caption: for word vectors the token words (the text's
  // lower-cased whitespace words when it has no tokens), for the hashed bag
  // the text's lower-cased whitespace words.
  std::vector<std::string> Words(const stages::StoredCaption& caption) const;
  // Table rows (word vectors) or bag ids with [CLS] and [SEP] (hashed bag).
  std::vector<int64_t> Encode(const std::vector<std::string>& words) const;
  // Pads the encoded captions into one batch on `device`.
  T2lText Batch(const std::vector<const std::vector<int64_t>*>& encoded,
                torch::Device device) const;

  const T2lOptions options;

 private:
  std::unique_ptr<text::WordVectors> table_;
};

// FNV-1a 64 of `word`, modulo `buckets`.
int64_t HashBucket(const std::string& word, int64_t buckets);

struct T2lLosses {
  torch::Tensor total;
  torch::Tensor text_path;    // SL1(D(z_T), l̃), masked
  torch::Tensor latent_path;  // SL1(D(z_L), l̃), masked
  torch::Tensor similarity;   // SL1(z_T, z_L), plain mean
};

class T2lModelImpl : public torch::nn::Module {
 public:
  T2lModelImpl(const T2lOptions& options, int64_t latent_dim);

  // z_T [B, d].
  torch::Tensor EncodeText(const T2lText& text);
  T2lLosses Loss(const T2lText& text,
                 const torch::Tensor& latents,
                 const torch::Tensor& latent_valid);
  // D(E_txt(text), latent_valid): [B, J, 3C].
  torch::Tensor Predict(const T2lText& text, const torch::Tensor& latent_valid);

  const T2lOptions options;
  const int64_t latent_dim;
  torch::nn::Embedding bag{nullptr};  // hashed bag only
  FirstTokenEncoder text_encoder{nullptr};
  FirstTokenEncoder latent_encoder{nullptr};
  TimeQueryDecoder latent_decoder{nullptr};
};
TORCH_MODULE(T2lModel);

// Inference: the normalised latents [J, 3C] (CPU) of one caption's words,
// in eval mode without gradients (the model's mode is restored).
torch::Tensor PredictLatents(T2lModel& model,
                             const T2lTextBackend& backend,
                             const std::vector<std::string>& words,
                             int64_t num_latents);

// t2l/model.json and its loader (eval mode, CPU).
Json T2lModelJson(const T2lModel& model);
T2lModel LoadT2lModel(const std::string& dir);

}  // namespace comand::torch_stages
