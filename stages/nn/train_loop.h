#pragma once
// The one training loop of every network in the pipeline: the PAE
// (models.md §1.3), L2M and T2L (§3, §4), the evaluator (evaluation.md §4)
// and the multi-action classifier (eval/torch/action_classifier.h).
//
// What the loop owns. The batches (an epoch permutation of the training
// samples, or the network's own sampler), the per-step seeding, the
// optimiser step (through a pluggable TrainOptimizer, so each network keeps
// its exact optimiser and schedule), validation after every epoch, the
// selection of the best epoch, checkpoints and resume, progress (counted in
// "steps"), the time per step and the loss history. What a network supplies
// (TrainLoopSpec): its model, the loss of one batch, and optionally its
// validation loss, optimiser, sampler, seeding and a note for the epoch log.
//
// One step k (0-based) of epoch e = k div n, with n = StepsPerEpoch():
//   indices = spec.sample(k), or slice (k mod n) of EpochPermutation(seed, e)
//   seeds   = spec.step_seeds(k), or StepSeed(seed, k) for both
//   torch::manual_seed(seeds.torch) when seeds.seed_torch
//   rng     = std::mt19937_64(seeds.rng), handed to the loss
//   optimizer->ZeroGrad(); loss = spec.train_loss(indices, &rng)
//   loss.backward(); AllReduceGradients(model)   <- the data-parallel hook
//   optimizer->Step(k); history += loss.item<double>()
// At the end of an epoch (k + 1 ≡ 0 mod n, or the last step) the loop
// validates (model in eval mode under NoGradGuard, then back to train mode),
// appends {epoch, steps, train_loss, val_loss} to the history (train_loss is
// the mean of the epoch's step losses; val_loss null without validation),
// keeps the model when its score is the lowest so far (score = val_loss, or
// −epoch when val_loss is NaN, so the last epoch wins), and checkpoints when
// spec.checkpoint_min_steps steps have passed since the last checkpoint (0:
// every epoch) and always after the last step.
//
// Determinism and the resume contract. Step k's draws depend only on
// (seed, k) and its batch only on (seed, e), unless spec.sample keeps its own
// state; the optimiser state, the step and the history are in the
// checkpoint. So, at the same libtorch thread count (style.md §8), a run
// killed at any point and resumed from its CheckpointStore computes bit for
// bit the uninterrupted run: the same weights, the same history, the same
// kept epoch. A checkpoint holds "model" (Module::save), the optimiser's own
// keys (TrainOptimizer::Save), "step", "seed" and "num_samples"; beside it
// "<checkpoint>.json" holds the history. Resuming with another seed or
// training-set size throws InputError naming the checkpoint. Without a
// store (nullptr) the loop keeps the best model in memory and cannot resume.

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/types.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/stage.h"

namespace comand::torch_stages {

// The sample order of epoch `epoch`: a permutation of 0..num_samples−1 from
// a Fisher–Yates shuffle driven by std::mt19937_64(seed + epoch), each draw
// j ∈ [0, i] taken by rejection sampling (unbiased and the same on every
// standard library, unlike std::shuffle or std::uniform_int_distribution).
std::vector<int64_t> EpochPermutation(int64_t num_samples,
                                      uint64_t seed,
                                      int64_t epoch);

// The seed of step `step` of a run seeded `seed` (SplitMix64 of both).
uint64_t StepSeed(uint64_t seed, int64_t step);

// The optimiser and schedule of one network. The loop calls ZeroGrad()
// before the loss, Step(k) after the backward pass (and the gradient hook),
// Save()/Load() inside its checkpoint archive. Implementations own their
// state; Save() must write plain keys (not torch::optim's per-pointer ones
// where avoidable) so that the same state gives the same bytes.
class TrainOptimizer {
 public:
  virtual ~TrainOptimizer() = default;
  // Clears (or resets to undefined) the gradients of the parameters.
  virtual void ZeroGrad() = 0;
  // One update from the gradients now in the parameters, at 0-based `step`
  // (the schedule's position; Adam's count is step + 1).
  virtual void Step(int64_t step) = 0;
  // Writes / restores the optimiser state into / from the checkpoint archive
  // (the model has been loaded before Load()).
  virtual void Save(torch::serialize::OutputArchive* archive) const = 0;
  virtual void Load(torch::serialize::InputArchive* archive) = 0;
};

// torch::optim::AdamW(lr, weight_decay) over `parameters`; its state is
// checkpointed by parameter position ("adam/<i>/step|exp_avg|exp_avg_sq").
std::unique_ptr<TrainOptimizer> MakeAdamW(std::vector<torch::Tensor> parameters,
                                          double lr,
                                          double weight_decay);

// How step k seeds its draws.
struct StepSeeds {
  bool seed_torch = true;  // torch::manual_seed(torch) before the loss
  uint64_t torch = 0;      // libtorch's global generator (dropout, …)
  uint64_t rng = 0;        // the std::mt19937_64 handed to the loss
};

struct TrainLoopSpec {
  std::string name;                          // "l2m": logs and progress
  std::shared_ptr<torch::nn::Module> model;  // trained in place
  int64_t num_samples = 0;                   // training-set size (> 0)
  int64_t batch_size = 32;                   // samples per step (> 0)
  // true: n = num_samples div batch_size and the remainder of the
  // permutation is dropped; false: n = ceil(num_samples / batch_size) and the
  // last batch of an epoch may be short.
  bool drop_last = false;
  int64_t epochs = 1;  // budget when steps == 0
  int64_t steps = 0;   // > 0: budget in steps
  uint64_t seed = 0;
  // The default optimiser (when `optimizer` is null): AdamW at a constant
  // lr over model->parameters().
  double lr = 1e-4;
  double weight_decay = 0.01;
  std::shared_ptr<TrainOptimizer> optimizer;
  // The loss of one training batch (model in train mode, with grad), a 0-dim
  // tensor: the sample indices of the step and the step's generator.
  std::function<torch::Tensor(const std::vector<int64_t>&, std::mt19937_64*)>
      train_loss;
  // The validation loss (model in eval mode, no grad); NaN when there is no
  // validation set (then the last epoch is kept). Empty: no validation at
  // all; the final weights are kept and nothing is saved as "best".
  std::function<double()> val_loss;
  // Optional. The seeds of step k (default: StepSeed(seed, k) for both).
  std::function<StepSeeds(int64_t step)> step_seeds;
  // Optional. The indices of step k (default: the epoch permutation). A
  // sampler with its own state makes the run not resumable.
  std::function<std::vector<int64_t>(int64_t step)> sample;
  // Optional. Appended to the epoch's log line (", lr 1e-4"), given the
  // number of steps done.
  std::function<std::string(int64_t steps_done)> epoch_note;
  // Checkpoint at an epoch end only once this many steps have passed since
  // the last checkpoint (0: every epoch); the last step always checkpoints.
  int64_t checkpoint_min_steps = 0;
};

struct TrainLoopResult {
  Json epochs = Json::array();  // {epoch, steps, train_loss, val_loss}
  int64_t kept_epoch = -1;      // the epoch whose weights are in the model
  int64_t total_steps = 0;
  int64_t steps_per_epoch = 0;
  int64_t resumed_from_step = 0;
  double seconds = 0;               // wall time of the steps this call ran
  double seconds_per_step = 0;      // over the steps this call ran
  std::vector<double> step_losses;  // loss of each step this call ran
};

// The steps per epoch n of `spec` (see drop_last); throws c10::Error when
// there are no samples or the batch is empty.
int64_t StepsPerEpoch(const TrainLoopSpec& spec);

// Runs (or resumes from `checkpoints`, which may be null) the whole budget;
// returns with the kept epoch's weights loaded into spec.model, in train
// mode.
TrainLoopResult RunTrainLoop(const TrainLoopSpec& spec,
                             CheckpointStore* checkpoints);

// The train.json entries of a stage that trained one network with this loop
// (epochs, kept_epoch, steps, steps_per_epoch, parameters, train_clips,
// val_clips); the stage adds its own.
Json TrainHistoryJson(const TrainLoopResult& r,
                      int64_t parameters,
                      int64_t train_clips,
                      int64_t val_clips);

// The StageReport of such a stage: `outputs`, the steps as items, the loss
// summary (first and final train loss, final validation loss, kept epoch,
// parameters, train_clips) and the time per step.
StageReport TrainedStageReport(const TrainLoopResult& r,
                               int64_t parameters,
                               int64_t train_clips,
                               std::vector<std::string> outputs);

}  // namespace comand::torch_stages
