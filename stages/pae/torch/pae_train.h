#pragma once
// PAE training: the reference optimiser and schedule of models.md §1.3, the
// per-epoch shuffle, and resumable trainer state.
//
// Schedule. With n = ceil(num_windows / batch_size) batches per epoch, step
// k (0-based) is batch i = k mod n of epoch e = k div n and sits at the
// fractional epoch t = e + i/n = k/n. The cosine period T is the whole
// budget: `epochs`, or steps/n epochs when `steps` > 0. Then
//   η_t  = 0.5 (1 + cos(π t / T))
//   lr_t = lr_min + (lr − lr_min) η_t
//   wd_t = weight_decay · η_t · sqrt(batch_size / (num_windows · T))
// and one step at Adam step count k (1-based) is the reference's "AdamWR":
//   m ← β1 m + (1 − β1) g,   v ← β2 v + (1 − β2) g²
//   p ← p·(1 − wd_t) − lr_t·sqrt(1 − β2^k)/(1 − β1^k) · m / (sqrt(v) + ε)
// with β 0.9/0.999 and ε 1e-8: the decay is multiplicative and not scaled
// by lr. (torch::optim::Adam differs only in where ε sits, models.md §1.3.)
//
// Speed. The optimiser (PaeAdamWR) moves every parameter of the model into one
// flat buffer (the parameters become views of it) and gathers the gradients
// into a second one with one cat, so the decay and the whole Adam update
// are a few ops over one tensor instead of a few per parameter.
//
// Determinism. Nothing in a step draws random numbers, and the batch order
// of epoch e depends only on (seed, e) (EpochPermutation, train_loop.h), so
// a run resumed from a checkpoint is bit
// for bit the uninterrupted run, at the same libtorch thread count (style.md
// §8: intra-op reductions split by thread).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/types.h>

#include "stages/nn/train_loop.h"
#include "stages/pae/torch/pae_model.h"

namespace comand::torch_stages {

// The schedule values of one step (see the file comment).
struct PaeSchedule {
  double epoch = 0;         // t, fractional epochs since the start
  double eta = 1;           // cosine factor η_t in [0, 1]
  double lr = 0;            // Adam learning rate lr_t
  double weight_decay = 0;  // multiplicative decay wd_t of this step
};

// n = ceil(num_windows / batch_size): batches per epoch (the last one may be
// short). num_windows and batch_size must be > 0.
int64_t PaeStepsPerEpoch(int64_t num_windows, int64_t batch_size);

// The step budget: options.steps when > 0, else epochs · n.
int64_t PaeTotalSteps(const PaeOptions& options, int64_t num_windows);

// The schedule at 0-based `step` for a training set of `num_windows`.
PaeSchedule PaeScheduleAt(const PaeOptions& options,
                          int64_t num_windows,
                          int64_t step);

// The reconstruction loss of one batch [b, D, Tw] float32: the MSE of
// model(batch) over all b·D·Tw elements, a 0-dim tensor with grad. Throws
// c10::Error unless 1 <= b <= max_batch.
torch::Tensor PaeLoss(PeriodicAutoencoder& model,
                      const torch::Tensor& batch,
                      int64_t max_batch);

// The reference "AdamWR" step of the file comment as a TrainOptimizer
// (stages/nn/train_loop.h), at the schedule PaeScheduleAt(options,
// num_windows, step). The model's parameters become views into one flat
// buffer (values unchanged); if something later replaces their storage
// (to(), Module::load()), the next ZeroGrad() copies them back in.
// ZeroGrad() resets the gradients to undefined, so backward hands each
// parameter its fresh gradient instead of adding it to a zeroed one. Save()
// writes "adam_exp_avg" and "adam_exp_avg_sq" ([P] float32, P = number of
// parameter elements); Load() expects them of that shape (c10::Error
// otherwise) and must follow the model's load.
class PaeAdamWR : public TrainOptimizer {
 public:
  PaeAdamWR(PeriodicAutoencoder model,
            const PaeOptions& options,
            int64_t num_windows);
  void ZeroGrad() override;
  void Step(int64_t step) override;
  void Save(torch::serialize::OutputArchive* archive) const override;
  void Load(torch::serialize::InputArchive* archive) override;

 private:
  // Makes parameters_ views of flat_, keeping the current values (and the
  // Adam state, moved to their device).
  void Flatten();
  // Whether parameters_ still alias flat_.
  bool IsFlat() const;

  PaeOptions options_;
  int64_t num_windows_;
  std::vector<torch::Tensor> parameters_;
  torch::Tensor flat_;       // [P] all parameters, in model->parameters() order
  torch::Tensor flat_grad_;  // [P] their gradients, gathered each step
  std::vector<torch::Tensor> grad_views_;  // scratch: the grads, flattened
  torch::Tensor exp_avg_;                  // [P] Adam m
  torch::Tensor exp_avg_sq_;               // [P] Adam v
  torch::Tensor denom_;                    // [P] scratch for sqrt(v) + eps
};

// The PAE's TrainLoopSpec::step_seeds: nothing in a step draws random
// numbers, so libtorch's generator is left alone.
StepSeeds PaeStepSeeds(int64_t step);

// Steps a PeriodicAutoencoder by hand with the schedule above (benchmarks
// and tests; the stage runs RunTrainLoop with PaeAdamWR, which computes the
// same steps). The caller owns the windows and gathers each batch from
// BatchIndices(); the trainer owns the optimizer, the step counter and the
// shuffle.
//
//   PaeTrainer trainer(model, options, windows.size(0), seed);
//   while (!trainer.Done()) {
//     const auto idx = trainer.BatchIndices();
//     trainer.TrainStep(windows.index_select(0, torch::tensor(idx)));
//   }
class PaeTrainer {
 public:
  // `model` is shared with the caller (a module holder) and trained in
  // place; move it to its device first. num_windows > 0 is the
  // training-set size that defines n and wd_t; options must pass Check().
  // The model's parameters become views into the trainer's flat buffer
  // (values unchanged); if something later replaces their storage (to(),
  // Module::load()), the next TrainStep() copies them back in.
  PaeTrainer(PeriodicAutoencoder model,
             const PaeOptions& options,
             int64_t num_windows,
             uint64_t seed);

  // Indices (into the training windows) of the batch of step StepIndex():
  // slice i of epoch e's permutation, batch_size long except for the last
  // batch of an epoch. Recomputes the permutation once per epoch.
  std::vector<int64_t> BatchIndices();

  // One training step on `batch` [b, D, Tw] float32 (b ≤ batch_size, on the
  // model's device): forward, MSE over all b·D·Tw elements, backward, the
  // decay and the Adam update at this step's schedule; then StepIndex()
  // advances. Returns the loss before the update, a detached 0-dim tensor
  // (no host sync; call .item<float>() to read it).
  torch::Tensor TrainStep(const torch::Tensor& batch);

  // Steps taken so far (0 before the first TrainStep).
  int64_t StepIndex() const { return step_; }
  // PaeTotalSteps(options, num_windows).
  int64_t TotalSteps() const { return total_steps_; }
  // n, batches per epoch.
  int64_t StepsPerEpoch() const { return steps_per_epoch_; }
  // StepIndex() >= TotalSteps().
  bool Done() const { return step_ >= total_steps_; }
  // The schedule of the next step.
  PaeSchedule Schedule() const;

  // Writes the model parameters and buffers, the Adam state, the step, the
  // seed and num_windows to `path` (a torch::serialize archive, overwriting
  // it). The caller writes to a temporary name and renames (style.md §8).
  void Save(const std::string& path) const;

  // Restores what Save() wrote into this trainer's model and optimizer (the
  // model's sizes must match). Throws InputError naming `path` when the
  // checkpoint belongs to another seed or training-set size, c10::Error when
  // the file is not a readable PAE checkpoint.
  void Load(const std::string& path);

  PeriodicAutoencoder model() const { return model_; }

 private:
  PeriodicAutoencoder model_;
  PaeOptions options_;
  int64_t num_windows_;
  uint64_t seed_;
  int64_t steps_per_epoch_;
  int64_t total_steps_;
  int64_t step_ = 0;
  PaeAdamWR optimizer_;
  int64_t permutation_epoch_ = -1;  // epoch of permutation_, −1: none yet
  std::vector<int64_t> permutation_;
};

}  // namespace comand::torch_stages
