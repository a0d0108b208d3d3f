#pragma once
// The action classifier of multi-action scoring (eval/multiaction.h): a
// 2-layer GRU over a 2 s window of the normalised 67-d motion feature
// (models.md §0, the PAE/L2M input), its last layer's final hidden state
// into a linear layer over the labels.
//
// Training runs the one training loop (stages/nn/train_loop.h): AdamW
// (weight decay 0.01) on cross-entropy, batches of `batch_size` windows
// drawn uniformly with replacement by a std::mt19937_64 seeded with the run
// seed; libtorch's generator is seeded from the seed before the weights are
// made and before each step (dropout), so a run repeats exactly at a fixed
// thread count. No validation and no checkpoints: training takes seconds.

#include <cstdint>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>
#include <torch/types.h>

namespace comand::eval_torch {

struct ActionClassifierOptions {
  int64_t hidden = 128;     // GRU width
  int64_t layers = 2;       // GRU layers
  double dropout = 0.1;     // between the GRU layers
  int64_t steps = 600;      // optimiser steps
  int64_t batch_size = 64;  // windows per step
  double lr = 1e-3;         // AdamW learning rate
};

class ActionClassifierImpl : public torch::nn::Module {
 public:
  ActionClassifierImpl(int64_t input_dim,
                       int64_t num_labels,
                       const ActionClassifierOptions& options);
  // Logits [B, labels] of windows [B, T, input_dim].
  torch::Tensor forward(const torch::Tensor& windows);

 private:
  torch::nn::GRU gru_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(ActionClassifier);

struct ClassifierFit {
  ActionClassifier model{nullptr};
  double first_loss = 0.0, final_loss = 0.0;  // mean of the first/last 20
  double train_accuracy = 0.0;                // on all training windows
};

// Trains on `windows` [N, T, D] f32 with labels [N] (int64 in [0, labels))
// on `device`. Throws InputError when N is 0 or a label is out of range.
ClassifierFit TrainActionClassifier(const torch::Tensor& windows,
                                    const torch::Tensor& labels,
                                    int64_t num_labels,
                                    const ActionClassifierOptions& options,
                                    uint64_t seed,
                                    const torch::Device& device);

// The predicted label of each window [N, T, D] (eval mode, batches of 256).
std::vector<int64_t> PredictActions(ActionClassifier& model,
                                    const torch::Tensor& windows);

}  // namespace comand::eval_torch
