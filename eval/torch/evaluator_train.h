#pragma once
// Training the evaluator (evaluation.md §4 and §11.3): items, batches, the
// contrastive objective, the trainer with checkpoints, R-precision.
//
// Items (§2.3). A clip is a normalised motion with its captions. Each time a
// clip enters a batch, one caption is drawn uniformly, the crop length is
// L' = ⌊L/4⌋·4 ("single", p = 2/3) or (⌊L/4⌋−1)·4 ("double", p = 1/3),
// capped at 196 frames, the start is drawn uniformly in [0, L − L'], and the
// crop is zero-padded to 196 frames. Texts are [sos] + the first 20 tokens +
// [eos], padded with unk/OTHER to 22 positions; a word not in the word table
// becomes unk with POS OTHER.
//
// Objective. With text and motion embeddings t, m of a batch of B items and
// d = ‖t − m + 1e-6‖ (torch pairwise_distance), the loss is
//   mean(d(t_i, m_i)²) + mean(max(0, margin − d(t_i, m_{(i+s) mod B}))²)
// with the shift s drawn uniformly in {0, …, B−2} (randint(0, B−1), so 0 is
// possible, §8 item 5). Two Adam optimisers (text encoder; motion encoder
// together with the movement encoder), each network's gradient norm clipped
// to clip_norm, all three trained jointly from random initialisation.
//
// Determinism. The batch order of epoch e is train_loop.h's
// EpochPermutation(seed, e); the draws of step k (captions, crops, shift)
// come from a std::mt19937_64 seeded with seed + φ·(k + 1) (φ the 64-bit
// golden ratio), and libtorch's generator (the movement encoder's dropout)
// is seeded with seed + φ·(k + 1) + 1 before each step; validation uses
// fixed draws. A run
// resumed from a checkpoint repeats the uninterrupted run at the same thread
// count.

#include <array>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <torch/types.h>

#include "eval/torch/evaluator_model.h"
#include "pipeline/core/eigen_types.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/text/captions.h"
#include "stages/evaluator/evaluator_options.h"

namespace comand {
class CheckpointStore;
}

namespace comand::eval_torch {

// One caption as the text encoder reads it: kMaxTextLen + 2 positions.
struct TextInput {
  std::vector<int64_t> words;  // rows of the word table
  std::vector<int64_t> pos;    // POS classes 0..14
  int64_t length = 0;          // sent_len, sos and eos included
};
TextInput MakeTextInput(const std::vector<text::Token>& tokens,
                        const WordTable& table,
                        int64_t max_text_len = kMaxTextLen);

struct EvaluatorClip {
  RowMatrixXf motion;            // [L, dim_pose], normalised, L >= 8
  std::vector<TextInput> texts;  // at least one
};

struct EvaluatorBatch {
  torch::Tensor motions;   // [B, 196, dim_pose] f32
  torch::Tensor m_lens;    // [B] i64, multiples of 4
  torch::Tensor words;     // [B, 22, dim_word] f32
  torch::Tensor pos;       // [B, 22, 15] f32 one-hots
  torch::Tensor cap_lens;  // [B] i64
};

// Draws caption and crop of clips[indices] (see the file comment).
EvaluatorBatch MakeEvaluatorBatch(const std::vector<EvaluatorClip>& clips,
                                  const std::vector<int64_t>& indices,
                                  const WordTable& table,
                                  std::mt19937_64* rng,
                                  torch::Device device);

// The encoder inputs of given texts, without draws (for evaluation):
// words [B, 22, Dw], pos [B, 22, 15] one-hots, cap_lens [B] i64.
void MakeTextTensors(const std::vector<TextInput>& texts,
                     const WordTable& table,
                     torch::Device device,
                     torch::Tensor* words,
                     torch::Tensor* pos,
                     torch::Tensor* cap_lens);

// Given normalised motions (each [L, dim_pose] with 4 <= L <= 196, already
// cropped), zero-padded to [B, 196, dim_pose]; m_lens [B] i64 = L.
void MakeMotionTensors(const std::vector<const RowMatrixXf*>& motions,
                       torch::Device device,
                       torch::Tensor* padded,
                       torch::Tensor* m_lens);

// The contrastive loss of one batch with negatives shifted by `shift`.
torch::Tensor ContrastiveLoss(const torch::Tensor& text,
                              const torch::Tensor& motion,
                              double margin,
                              int64_t shift);

// Text → motion R-precision top-1/2/3 over consecutive blocks of `pool` rows
// (a last partial block is dropped), evaluation.md §5.3. pool >= 2.
std::array<double, 3> RPrecision(const torch::Tensor& text,
                                 const torch::Tensor& motion,
                                 int64_t pool);

// The evaluation of a set of clips with fixed draws (a fixed permutation
// into batches of min(batch_size, n) clips, drop_last, fixed captions and
// crops). The loss of a batch is the training loss averaged over every
// shift in {0, ..., B-2}: the expectation of the official single draw.
struct ValidationResult {
  double loss = 0;                      // mean over batches
  std::array<double, 3> r_precision{};  // pool = min(32, n)
  int64_t pool = 0;
  int64_t items = 0;
};
ValidationResult Validate(Evaluator model,
                          const std::vector<EvaluatorClip>& clips,
                          const WordTable& table,
                          const EvaluatorOptions& options,
                          uint64_t seed,
                          torch::Device device);

// Trains `model` in place with the one training loop
// (stages/nn/train_loop.h): batches of min(batch_size, |train|) clips,
// drop_last; the two Adam optimisers with clipping; validation (Validate)
// after every epoch; the parameters of the lowest validation loss (the last
// epoch without validation clips) left in `model`, in eval mode. With
// `checkpoints`, it checkpoints at the end of an epoch once 50 steps have
// passed since the last checkpoint (every epoch when epochs are longer), and
// at the end; it resumes from the latest one. Throws InputError with fewer
// than 2 training clips.
struct TrainResult {
  Json epochs = Json::array();  // {epoch, steps, train_loss, val_loss}
  int64_t kept_epoch = -1;
  ValidationResult validation;  // of the kept model
  int64_t steps = 0;
  int64_t resumed_from_step = 0;
  double seconds = 0;  // of the steps this call ran
};
TrainResult TrainEvaluator(Evaluator model,
                           const EvaluatorOptions& options,
                           const std::vector<EvaluatorClip>& train,
                           const std::vector<EvaluatorClip>& val,
                           const WordTable& table,
                           uint64_t seed,
                           torch::Device device,
                           CheckpointStore* checkpoints = nullptr);

}  // namespace comand::eval_torch
