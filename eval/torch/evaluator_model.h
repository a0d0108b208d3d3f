#pragma once
// clang-format off
// The text-to-motion evaluator networks (evaluation.md §3) and the project's
// evaluator weights file.
//
// Networks (names, layers and parameter names as in T2M networks/modules.py,
// so that the official state-dict keys map one to one):
//   MovementConvEncoder   main.0 Conv1d(dim_pose-4 → Hm, 4, 2, 1), Dropout,
//                         LeakyReLU(0.2), main.3 Conv1d(Hm → Lm, 4, 2, 1),
//                         Dropout, LeakyReLU(0.2), out_net Linear(Lm → Lm);
//                         [B, T, dim_pose] → [B, ⌊T/4⌋, Lm]; the last four
//                         dims (foot contacts) are never read.
//   MotionEncoderBiGRUCo  input_emb Linear(Lm → H), bidirectional GRU(H → H)
//                         from the learned state `hidden` [2, 1, H] over the
//                         first m_len / unit_length snippets, [h_fwd, h_bwd]
//                         → output_net Linear(2H → H), LayerNorm(H),
//                         LeakyReLU(0.2), Linear(H → E).
//   TextEncoderBiGRUCo    word + pos_emb(Linear(15 → Dw) of the one-hot) →
//                         input_emb Linear(Dw → Ht) → bidirectional GRU(Ht)
//                         over the first cap_len positions → output_net as
//                         above (Ht → E).
// The GRUs are packed: rows are sorted by length (descending, stable) inside
// the encoders and returned in input order.
//
// Weights file (HDF5, written by SaveEvaluatorWeights and by
// tools/convert_evaluator.py; every size is inferred from the shapes):
//   /movement_encoder/<key>  f32  one dataset per state-dict key, e.g.
//   /text_encoder/<key>           /text_encoder/gru.weight_ih_l0 [3Ht, Ht]
//   /motion_encoder/<key>         (keys of evaluation.md §3.5)
//   /stats/mean, /stats/std  [dim_pose] f32  optional: the normalisation the
//                            evaluator expects its motions in
//   /words/words             [N] str        optional word table: the
//   /words/vectors           [N, Dw] f32    vocabulary ("sos", "eos", "unk"
//                                           included) and its vectors
//   attributes on "/" (strings): format "comand-evaluator-weights",
//   version "1", unit_length "4", max_text_len "20", source (where the
//   weights came from), and for information dim_pose, dim_word,
//   movement_hidden, movement_latent, motion_hidden, text_hidden,
//   embedding_size.
// clang-format on

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>
#include <torch/types.h>

namespace comand::eval_torch {

constexpr int64_t kNumPos = 15;       // POS one-hot width (evaluation.md §2.4)
constexpr int64_t kFootContacts = 4;  // dims the movement encoder drops
constexpr int64_t kUnitLength = 4;    // frames per snippet
constexpr int64_t kMaxTextLen = 20;   // tokens before sos/eos
constexpr int64_t kMaxMotionLength = 196;  // padded motion frames

struct EvaluatorSizes {
  int64_t dim_pose = 263;         // motion features (movement input + 4)
  int64_t movement_hidden = 512;  // main.0 channels
  int64_t movement_latent = 512;  // main.3 channels = out_net width
  int64_t motion_hidden = 1024;   // motion GRU state
  int64_t dim_word = 300;         // word vectors
  int64_t text_hidden = 512;      // text GRU state
  int64_t embedding_size = 512;   // output of both encoders

  // The official evaluator (evaluation.md §3) with `dim_word`-d vectors.
  static EvaluatorSizes Official(int64_t dim_word = 300) {
    EvaluatorSizes s;
    s.dim_word = dim_word;
    return s;
  }
};

class MovementConvEncoderImpl : public torch::nn::Module {
 public:
  MovementConvEncoderImpl(int64_t input_size,
                          int64_t hidden_size,
                          int64_t output_size);
  // [B, T, input_size] → [B, ⌊⌊T/2⌋/2⌋, output_size].
  torch::Tensor forward(const torch::Tensor& inputs);
  torch::nn::Sequential main{nullptr};
  torch::nn::Linear out_net{nullptr};
};
TORCH_MODULE(MovementConvEncoder);

class MotionEncoderBiGRUCoImpl : public torch::nn::Module {
 public:
  MotionEncoderBiGRUCoImpl(int64_t input_size,
                           int64_t hidden_size,
                           int64_t output_size);
  // inputs [B, S, input_size]; lengths [B] int64 snippets, 1 ≤ len ≤ S, any
  // order → [B, output_size] in input order.
  torch::Tensor forward(const torch::Tensor& inputs,
                        const torch::Tensor& lengths);
  torch::nn::Linear input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // [2, 1, hidden_size]
};
TORCH_MODULE(MotionEncoderBiGRUCo);

class TextEncoderBiGRUCoImpl : public torch::nn::Module {
 public:
  TextEncoderBiGRUCoImpl(int64_t word_size,
                         int64_t pos_size,
                         int64_t hidden_size,
                         int64_t output_size);
  // word_embs [B, L, word_size], pos_onehot [B, L, pos_size], cap_lens [B]
  // int64 (sos and eos included), 1 ≤ len ≤ L, any order → [B, output_size]
  // in input order.
  torch::Tensor forward(const torch::Tensor& word_embs,
                        const torch::Tensor& pos_onehot,
                        const torch::Tensor& cap_lens);
  torch::nn::Linear pos_emb{nullptr};
  torch::nn::Linear input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // [2, 1, hidden_size]
};
TORCH_MODULE(TextEncoderBiGRUCo);

// The three networks together.
class EvaluatorImpl : public torch::nn::Module {
 public:
  explicit EvaluatorImpl(const EvaluatorSizes& sizes);

  // motions [B, T, dim_pose] (normalised, zero after m_len; T is 196 in the
  // protocol), m_lens [B] int64 frames with unit_length ≤ m_len ≤ T →
  // [B, E], rows in input order. The GRU reads m_len / unit_length
  // snippets.
  torch::Tensor EncodeMotion(const torch::Tensor& motions,
                             const torch::Tensor& m_lens);
  // words [B, L, dim_word], pos [B, L, 15], cap_lens [B] int64 with
  // 1 ≤ cap_len ≤ L → [B, E], rows in input order.
  torch::Tensor EncodeText(const torch::Tensor& words,
                           const torch::Tensor& pos,
                           const torch::Tensor& cap_lens);

  const EvaluatorSizes sizes;
  MovementConvEncoder movement_encoder{nullptr};
  MotionEncoderBiGRUCo motion_encoder{nullptr};
  TextEncoderBiGRUCo text_encoder{nullptr};
};
TORCH_MODULE(Evaluator);

// The word table of a weights file: the vocabulary and its vectors.
class WordTable {
 public:
  WordTable() = default;
  // `vectors` is [words.size(), dim] row-major. Throws InputError naming
  // `source` on duplicate words, a size mismatch or a missing "sos", "eos"
  // or "unk".
  WordTable(std::vector<std::string> words,
            std::vector<float> vectors,
            int64_t dim,
            const std::string& source = "word table");
  bool empty() const { return words_.empty(); }
  int64_t Dim() const { return dim_; }
  int64_t Size() const { return static_cast<int64_t>(words_.size()); }
  // Row of `word` (exact match), or -1.
  int64_t Find(const std::string& word) const;
  // Row of `word`, or of "unk".
  int64_t Index(const std::string& word) const;
  const float* Vector(int64_t index) const { return &vectors_[index * dim_]; }
  const std::vector<std::string>& words() const { return words_; }
  const std::vector<float>& vectors() const { return vectors_; }

 private:
  std::vector<std::string> words_;
  std::vector<float> vectors_;
  std::unordered_map<std::string, int64_t> index_;
  int64_t dim_ = 0;
};

// What a weights file carries besides the parameters.
struct WeightsExtras {
  std::vector<float> mean, std;  // [dim_pose] each, or empty
  WordTable words;               // empty when the file has none
  std::string source;            // the "source" attribute
};

// The sizes a weights file's shapes imply. Throws InputError naming the file
// and the dataset on a missing tensor or inconsistent shapes.
EvaluatorSizes ReadEvaluatorSizes(const std::string& path);

// Loads a weights file: sizes from the shapes, every parameter checked
// (missing, misshapen or unexpected tensors throw InputError naming the file
// and dataset). The model is in eval mode.
Evaluator LoadEvaluatorWeights(const std::string& path,
                               WeightsExtras* extras = nullptr);

// Writes `model` (and `extras`) to `path` atomically.
void SaveEvaluatorWeights(const std::string& path,
                          Evaluator model,
                          const WeightsExtras& extras);

// `comand embed` (architecture.md §2): reads the .npy inputs, runs the
// evaluator in batches of `batch_size` rows and writes the .npy outputs.
// Empty text paths skip the text side (all four must then be empty).
// Throws InputError naming the file and the problem.
struct EmbedFiles {
  std::string weights, motions, m_lens, motion_out;
  std::string words, pos, cap_lens, text_out;
  int64_t batch_size = 256;
  std::string device = "cpu";
};
void RunEmbed(const EmbedFiles& files);

}  // namespace comand::eval_torch
