#include "eval/torch/action_classifier.h"

#include <algorithm>
#include <random>
#include <string>

#include <torch/nn/functional/loss.h>
#include <torch/types.h>
#include <torch/utils.h>

#include "pipeline/core/error.h"
#include "stages/nn/train_loop.h"

namespace comand::eval_torch {

ActionClassifierImpl::ActionClassifierImpl(
    int64_t input_dim,
    int64_t num_labels,
    const ActionClassifierOptions& options) {
  gru_ = register_module(
      "gru",
      torch::nn::GRU(torch::nn::GRUOptions(input_dim, options.hidden)
                         .num_layers(options.layers)
                         .dropout(options.layers > 1 ? options.dropout : 0.0)
                         .batch_first(true)));
  head_ =
      register_module("head", torch::nn::Linear(options.hidden, num_labels));
}

torch::Tensor ActionClassifierImpl::forward(const torch::Tensor& windows) {
  const auto out = gru_->forward(windows);
  const torch::Tensor h = std::get<1>(out);  // [layers, B, hidden]
  return head_->forward(h[h.size(0) - 1]);
}

ClassifierFit TrainActionClassifier(const torch::Tensor& windows,
                                    const torch::Tensor& labels,
                                    int64_t num_labels,
                                    const ActionClassifierOptions& options,
                                    uint64_t seed,
                                    const torch::Device& device) {
  const int64_t n = windows.size(0);
  if (n == 0 || labels.size(0) != n) {
    throw InputError("evaluate",
                     "multiaction",
                     "no labelled training windows for the action classifier");
  }
  if (labels.min().item<int64_t>() < 0 ||
      labels.max().item<int64_t>() >= num_labels) {
    throw InputError(
        "evaluate",
        "multiaction",
        "a window label is outside [0, " + std::to_string(num_labels) + ")");
  }
  torch::manual_seed(seed);
  ClassifierFit fit;
  fit.model = ActionClassifier(windows.size(2), num_labels, options);
  fit.model->to(device);
  const torch::Tensor x_all = windows.to(device);
  const torch::Tensor y_all = labels.to(device);
  // Windows drawn with replacement by one generator for the whole run (no
  // epochs, no validation, no checkpoints: training takes seconds).
  std::mt19937_64 sampler(seed ^ 0x6a09e667f3bcc908ull);
  torch_stages::TrainLoopSpec spec;
  spec.name = "action classifier";
  spec.model = fit.model.ptr();
  spec.num_samples = n;
  spec.batch_size = options.batch_size;
  spec.epochs = 0;
  spec.steps = options.steps;
  spec.seed = seed;
  spec.optimizer = torch_stages::MakeAdamW(fit.model->parameters(),
                                           options.lr,
                                           /*weight_decay=*/0.01);
  spec.sample = [&sampler, n, &options](int64_t /*step*/) {
    std::vector<int64_t> index(options.batch_size);
    for (int64_t& i : index) i = static_cast<int64_t>(sampler() % n);
    return index;
  };
  spec.step_seeds = [seed](int64_t step) {
    torch_stages::StepSeeds seeds;
    seeds.torch = seed + 0x9e3779b97f4a7c15ull * (step + 1);
    return seeds;
  };
  spec.train_loss = [&](const std::vector<int64_t>& index,
                        std::mt19937_64* /*rng*/) {
    const torch::Tensor rows = torch::tensor(index).to(device);
    return torch::nn::functional::cross_entropy(
        fit.model->forward(x_all.index_select(0, rows)),
        y_all.index_select(0, rows));
  };
  const std::vector<double> losses =
      torch_stages::RunTrainLoop(spec, /*checkpoints=*/nullptr).step_losses;
  const size_t m = std::min<size_t>(20, losses.size());
  if (m > 0) {
    for (size_t i = 0; i < m; ++i) {
      fit.first_loss += losses[i] / m;
      fit.final_loss += losses[losses.size() - 1 - i] / m;
    }
  }
  const std::vector<int64_t> predicted = PredictActions(fit.model, windows);
  const torch::Tensor y = labels.to(torch::kCPU).to(torch::kInt64).contiguous();
  int64_t correct = 0;
  for (int64_t i = 0; i < n; ++i)
    correct += predicted[i] == y.data_ptr<int64_t>()[i];
  fit.train_accuracy = static_cast<double>(correct) / n;
  return fit;
}

std::vector<int64_t> PredictActions(ActionClassifier& model,
                                    const torch::Tensor& windows) {
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  const torch::Device device = model->parameters().front().device();
  std::vector<int64_t> out;
  out.reserve(windows.size(0));
  for (int64_t b0 = 0; b0 < windows.size(0); b0 += 256) {
    const int64_t b = std::min<int64_t>(256, windows.size(0) - b0);
    const torch::Tensor arg =
        model->forward(windows.narrow(0, b0, b).to(device))
            .argmax(1)
            .to(torch::kCPU)
            .contiguous();
    out.insert(out.end(), arg.data_ptr<int64_t>(), arg.data_ptr<int64_t>() + b);
  }
  if (was_training) model->train();
  return out;
}

}  // namespace comand::eval_torch
