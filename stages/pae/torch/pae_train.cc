#include "stages/pae/torch/pae_train.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "pipeline/core/error.h"

namespace comand::torch_stages {
namespace {

constexpr double kBeta1 = 0.9;
constexpr double kBeta2 = 0.999;
constexpr double kAdamEpsilon = 1e-8;

// The cosine period T in epochs.
double PeriodEpochs(const PaeOptions& options, int64_t num_windows) {
  if (options.steps > 0) {
    return static_cast<double>(options.steps) /
           static_cast<double>(
               PaeStepsPerEpoch(num_windows, options.batch_size));
  }
  return static_cast<double>(options.epochs);
}

int64_t ReadInt(torch::serialize::InputArchive& archive,
                const std::string& key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toInt();
}

}  // namespace

int64_t PaeStepsPerEpoch(int64_t num_windows, int64_t batch_size) {
  TORCH_CHECK(num_windows > 0 && batch_size > 0,
              "PaeStepsPerEpoch: expected num_windows > 0 and batch_size > 0, "
              "got ",
              num_windows,
              " and ",
              batch_size);
  return (num_windows + batch_size - 1) / batch_size;
}

int64_t PaeTotalSteps(const PaeOptions& options, int64_t num_windows) {
  if (options.steps > 0) return options.steps;
  return options.epochs * PaeStepsPerEpoch(num_windows, options.batch_size);
}

PaeSchedule PaeScheduleAt(const PaeOptions& options,
                          int64_t num_windows,
                          int64_t step) {
  const int64_t n = PaeStepsPerEpoch(num_windows, options.batch_size);
  const double period = PeriodEpochs(options, num_windows);
  PaeSchedule s;
  // e + i/n with i = step mod n equals step / n exactly in real arithmetic;
  // the split keeps the integer part exact for long runs.
  s.epoch = static_cast<double>(step / n) +
            static_cast<double>(step % n) / static_cast<double>(n);
  s.eta = 0.5 * (1.0 + std::cos(M_PI * s.epoch / period));
  s.lr = options.lr_min + (options.lr - options.lr_min) * s.eta;
  s.weight_decay = options.weight_decay * s.eta *
                   std::sqrt(static_cast<double>(options.batch_size) /
                             (static_cast<double>(num_windows) * period));
  return s;
}

torch::Tensor PaeLoss(PeriodicAutoencoder& model,
                      const torch::Tensor& batch,
                      int64_t max_batch) {
  TORCH_CHECK(
      batch.dim() == 3 && batch.size(0) > 0 && batch.size(0) <= max_batch,
      "PaeLoss: expected a batch of 1..",
      max_batch,
      " windows [b, D, Tw], got ",
      batch.sizes());
  const PaeOutput out = model->forward(batch);
  return torch::mse_loss(out.reconstruction, batch);
}

StepSeeds PaeStepSeeds(int64_t /*step*/) {
  StepSeeds seeds;
  seeds.seed_torch = false;
  return seeds;
}

// ---------------------------------------------------------------- AdamWR

PaeAdamWR::PaeAdamWR(PeriodicAutoencoder model,
                     const PaeOptions& options,
                     int64_t num_windows)
    : options_(options),
      num_windows_(num_windows),
      parameters_(model->parameters()) {
  TORCH_CHECK(!parameters_.empty(), "PaeAdamWR: the model has no parameters");
  Flatten();
}

bool PaeAdamWR::IsFlat() const {
  const auto* base = static_cast<const char*>(flat_.data_ptr());
  int64_t offset = 0;
  for (const torch::Tensor& p : parameters_) {
    if (static_cast<const char*>(p.data_ptr()) !=
            base + offset * flat_.element_size() ||
        !p.is_contiguous()) {
      return false;
    }
    offset += p.numel();
  }
  return true;
}

void PaeAdamWR::Flatten() {
  torch::NoGradGuard no_grad;
  int64_t total = 0;
  for (const torch::Tensor& p : parameters_) total += p.numel();
  const torch::TensorOptions like = parameters_.front().options();
  torch::Tensor flat = torch::empty({total}, like);
  int64_t offset = 0;
  for (const torch::Tensor& p : parameters_) {
    flat.narrow(0, offset, p.numel()).copy_(p.reshape({-1}));
    offset += p.numel();
  }
  flat_ = flat;
  flat_grad_ = torch::zeros({total}, like);
  offset = 0;
  for (torch::Tensor& p : parameters_) {
    const int64_t n = p.numel();
    // set_data keeps p's identity (autograd leaf, module registration) and
    // swaps its storage for the slice.
    p.set_data(flat_.narrow(0, offset, n).view(p.sizes()));
    offset += n;
  }
  if (!exp_avg_.defined()) {
    exp_avg_ = torch::zeros({total}, like);
    exp_avg_sq_ = torch::zeros({total}, like);
  } else {
    exp_avg_ = exp_avg_.to(like.device());
    exp_avg_sq_ = exp_avg_sq_.to(like.device());
  }
  denom_ = torch::empty({total}, like);
}

void PaeAdamWR::ZeroGrad() {
  if (!IsFlat()) Flatten();
  // No zeroing: with undefined grads, backward hands each parameter its
  // freshly computed gradient instead of adding it to a zeroed one.
  for (torch::Tensor& p : parameters_) p.mutable_grad().reset();
}

void PaeAdamWR::Step(int64_t step) {
  const PaeSchedule schedule = PaeScheduleAt(options_, num_windows_, step);
  torch::NoGradGuard no_grad;
  grad_views_.clear();
  for (const torch::Tensor& p : parameters_) {
    TORCH_CHECK(p.grad().defined(), "PaeAdamWR: a parameter got no gradient");
    grad_views_.push_back(p.grad().reshape({-1}));
  }
  torch::cat_out(flat_grad_, grad_views_, 0);
  const double k = static_cast<double>(step + 1);
  const double bias1 = 1.0 - std::pow(kBeta1, k);
  const double bias2 = 1.0 - std::pow(kBeta2, k);
  exp_avg_.mul_(kBeta1).add_(flat_grad_, 1.0 - kBeta1);
  exp_avg_sq_.mul_(kBeta2).addcmul_(flat_grad_, flat_grad_, 1.0 - kBeta2);
  torch::sqrt_out(denom_, exp_avg_sq_).add_(kAdamEpsilon);
  // The update does not read p, so decaying first is the reference's
  // p·(1 − wd_t) − step exactly.
  flat_.mul_(1.0 - schedule.weight_decay);
  flat_.addcdiv_(exp_avg_, denom_, -schedule.lr * std::sqrt(bias2) / bias1);
}

void PaeAdamWR::Save(torch::serialize::OutputArchive* archive) const {
  // Plain keys (not torch::optim's per-pointer ones), so the same state
  // gives the same bytes in every run.
  archive->write("adam_exp_avg", exp_avg_.cpu());
  archive->write("adam_exp_avg_sq", exp_avg_sq_.cpu());
}

void PaeAdamWR::Load(torch::serialize::InputArchive* archive) {
  torch::Tensor exp_avg, exp_avg_sq;
  archive->read("adam_exp_avg", exp_avg);
  archive->read("adam_exp_avg_sq", exp_avg_sq);
  TORCH_CHECK(
      exp_avg.sizes() == flat_.sizes() && exp_avg_sq.sizes() == flat_.sizes(),
      "PaeAdamWR::Load: expected Adam state of shape ",
      flat_.sizes(),
      ", got ",
      exp_avg.sizes());
  exp_avg_ = exp_avg.to(flat_.device()).contiguous();
  exp_avg_sq_ = exp_avg_sq.to(flat_.device()).contiguous();
  // The model's load replaced the parameters' storage.
  Flatten();
}

// ---------------------------------------------------------------- trainer

PaeTrainer::PaeTrainer(PeriodicAutoencoder model,
                       const PaeOptions& options,
                       int64_t num_windows,
                       uint64_t seed)
    : model_(std::move(model)),
      options_(options),
      num_windows_(num_windows),
      seed_(seed),
      steps_per_epoch_(PaeStepsPerEpoch(num_windows, options.batch_size)),
      total_steps_(PaeTotalSteps(options, num_windows)),
      optimizer_(model_, options, num_windows) {}

PaeSchedule PaeTrainer::Schedule() const {
  return PaeScheduleAt(options_, num_windows_, step_);
}

std::vector<int64_t> PaeTrainer::BatchIndices() {
  const int64_t epoch = step_ / steps_per_epoch_;
  if (epoch != permutation_epoch_) {
    permutation_ = EpochPermutation(num_windows_, seed_, epoch);
    permutation_epoch_ = epoch;
  }
  const int64_t begin = (step_ % steps_per_epoch_) * options_.batch_size;
  const int64_t end = std::min(num_windows_, begin + options_.batch_size);
  return std::vector<int64_t>(permutation_.begin() + begin,
                              permutation_.begin() + end);
}

torch::Tensor PaeTrainer::TrainStep(const torch::Tensor& batch) {
  optimizer_.ZeroGrad();
  torch::Tensor loss = PaeLoss(model_, batch, options_.batch_size);
  loss.backward();
  optimizer_.Step(step_);
  ++step_;
  return loss.detach();
}

void PaeTrainer::Save(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive model_archive;
  model_->save(model_archive);
  archive.write("model", model_archive);
  optimizer_.Save(&archive);
  archive.write("step", c10::IValue(step_));
  archive.write("seed", c10::IValue(static_cast<int64_t>(seed_)));
  archive.write("num_windows", c10::IValue(num_windows_));
  archive.save_to(path);
}

void PaeTrainer::Load(const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  const auto seed = static_cast<uint64_t>(ReadInt(archive, "seed"));
  const int64_t num_windows = ReadInt(archive, "num_windows");
  if (seed != seed_) {
    throw InputError(path,
                     "seed",
                     "checkpoint was trained with seed " +
                         std::to_string(seed) + ", this run has " +
                         std::to_string(seed_));
  }
  if (num_windows != num_windows_) {
    throw InputError(
        path,
        "num_windows",
        "checkpoint was trained on " + std::to_string(num_windows) +
            " windows, this run has " + std::to_string(num_windows_));
  }
  torch::serialize::InputArchive model_archive;
  archive.read("model", model_archive);
  model_->load(model_archive);  // replaces the parameters' storage
  optimizer_.Load(&archive);
  step_ = ReadInt(archive, "step");
  permutation_epoch_ = -1;
}

}  // namespace comand::torch_stages
