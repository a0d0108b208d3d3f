#pragma once
// The training loop of the dual-encoder stages (l2m, t2l; models.md §3, §4):
// AdamW at a constant lr, an epoch permutation of the training samples, a
// checkpoint after every epoch (resuming after a kill from the last one),
// validation after every epoch and the weights of the best validation epoch
// kept.
//
// Determinism. Step k seeds torch's global generator (dropout) and a
// std::mt19937_64 handed to the batch builder (crops, blanks, caption
// picks) from (seed, k) alone, and the batch order of epoch e depends only
// on (seed, e) (EpochPermutation, pae_train.h). Validation draws nothing. So
// a run resumed from a checkpoint computes bit for bit the uninterrupted
// run, at the same libtorch thread count (style.md §8).

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/json_io.h"

namespace comand::torch_stages {

struct TrainLoopSpec {
  std::string name;                          // "l2m": logs and progress
  std::shared_ptr<torch::nn::Module> model;  // trained in place
  int64_t num_samples = 0;                   // training-set size (> 0)
  int64_t batch_size = 32;
  int64_t epochs = 1;  // budget when steps == 0
  int64_t steps = 0;   // > 0: budget in steps
  uint64_t seed = 0;
  double lr = 1e-4;
  double weight_decay = 0.01;
  // The loss of one training batch (the model in train mode, with grad):
  // the sample indices of the step and the step's generator.
  std::function<torch::Tensor(const std::vector<int64_t>&, std::mt19937_64*)>
      train_loss;
  // The validation loss (the model in eval mode, no grad); NaN when there is
  // no validation set (then the last epoch is kept).
  std::function<double()> val_loss;
};

struct TrainLoopResult {
  Json epochs = Json::array();  // {epoch, steps, train_loss, val_loss}
  int64_t kept_epoch = -1;
  int64_t total_steps = 0;
  int64_t steps_per_epoch = 0;
  int64_t resumed_from_step = 0;
  double seconds_per_step = 0;  // over the steps this call ran
};

// The seed of step `step` of a run seeded `seed` (SplitMix64 of both).
uint64_t StepSeed(uint64_t seed, int64_t step);

// Runs (or resumes from `checkpoints`) the whole budget; returns with the
// best epoch's weights loaded into spec.model.
TrainLoopResult RunTrainLoop(const TrainLoopSpec& spec,
                             CheckpointStore* checkpoints);

}  // namespace comand::torch_stages
