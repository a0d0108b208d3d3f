#include "stages/nn/train_loop.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include <glog/logging.h>
#include <torch/optim/adamw.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/logging.h"

namespace comand::torch_stages {
namespace {
namespace fs = std::filesystem;

// A uniform draw in [0, bound) from the full 64-bit output: reject the
// lowest (2^64 mod bound) values so every residue is equally likely.
uint64_t UniformBelow(std::mt19937_64* rng, uint64_t bound) {
  const uint64_t threshold = (0 - bound) % bound;  // 2^64 mod bound
  while (true) {
    const uint64_t r = (*rng)();
    if (r >= threshold) return r % bound;
  }
}

int64_t ReadInt(torch::serialize::InputArchive& archive,
                const std::string& key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toInt();
}

std::string StateKey(const torch::Tensor& p) {
  return c10::guts::to_string(p.unsafeGetTensorImpl());
}

class AdamWOptimizer : public TrainOptimizer {
 public:
  AdamWOptimizer(std::vector<torch::Tensor> parameters,
                 double lr,
                 double weight_decay)
      : parameters_(std::move(parameters)),
        optimizer_(parameters_,
                   torch::optim::AdamWOptions(lr).weight_decay(weight_decay)) {}
  void ZeroGrad() override { optimizer_.zero_grad(); }
  void Step(int64_t /*step*/) override { optimizer_.step(); }

  // By parameter position: torch::optim's own keys are pointers.
  void Save(torch::serialize::OutputArchive* archive) const override {
    for (size_t i = 0; i < parameters_.size(); ++i) {
      const auto it = optimizer_.state().find(StateKey(parameters_[i]));
      if (it == optimizer_.state().end()) continue;
      const auto& s =
          static_cast<const torch::optim::AdamWParamState&>(*it->second);
      const std::string k = "adam/" + std::to_string(i) + "/";
      archive->write(k + "step", c10::IValue(s.step()));
      archive->write(k + "exp_avg", s.exp_avg().cpu());
      archive->write(k + "exp_avg_sq", s.exp_avg_sq().cpu());
    }
  }

  void Load(torch::serialize::InputArchive* archive) override {
    optimizer_.state().clear();
    for (size_t i = 0; i < parameters_.size(); ++i) {
      const std::string k = "adam/" + std::to_string(i) + "/";
      c10::IValue step_value;
      if (!archive->try_read(k + "step", step_value)) continue;
      torch::Tensor exp_avg, exp_avg_sq;
      archive->read(k + "exp_avg", exp_avg);
      archive->read(k + "exp_avg_sq", exp_avg_sq);
      const torch::Device device = parameters_[i].device();
      auto state = std::make_unique<torch::optim::AdamWParamState>();
      state->step(step_value.toInt());
      state->exp_avg(exp_avg.to(device).contiguous());
      state->exp_avg_sq(exp_avg_sq.to(device).contiguous());
      optimizer_.state()[StateKey(parameters_[i])] = std::move(state);
    }
  }

 private:
  std::vector<torch::Tensor> parameters_;
  torch::optim::AdamW optimizer_;
};

// ---- The data-parallel hook (the one place for it) ----------------------
// Between the backward pass and the optimiser step, every replica must hold
// the same, averaged gradients. A later data-parallel issue all-reduces
// model.parameters()' grads here (sum, then divide by the world size). On a
// single process it is a no-op, so the numbers do not change.
void AllReduceGradients(torch::nn::Module& /*model*/) {}

// The history beside a checkpoint: the epochs so far and the best epoch.
struct History {
  Json epochs = Json::array();
  double best_val = INFINITY;
  int64_t best_epoch = -1;
  Json ToJson() const {
    return {
        {"epochs", epochs}, {"best_val", best_val}, {"best_epoch", best_epoch}};
  }
  static History FromJson(const Json& j) {
    History h;
    h.epochs = j.at("epochs");
    // INFINITY is written as null.
    h.best_val = j.at("best_val").is_number() ? j.at("best_val").get<double>()
                                              : INFINITY;
    h.best_epoch = j.at("best_epoch").get<int64_t>();
    return h;
  }
};

class Loop {
 public:
  Loop(const TrainLoopSpec& spec, CheckpointStore* checkpoints);
  TrainLoopResult Run();

 private:
  void Resume();
  std::vector<int64_t> Indices(int64_t step);
  double TrainStep(int64_t step);
  void EndEpoch(int64_t step);
  void KeepBest();
  void LoadBest();
  void SaveCheckpoint(int64_t step);

  const TrainLoopSpec& spec_;
  CheckpointStore* checkpoints_;
  std::shared_ptr<TrainOptimizer> optimizer_;
  TrainLoopResult result_;
  History history_;
  std::vector<int64_t> permutation_;
  int64_t permutation_epoch_ = -1;
  double epoch_loss_ = 0;
  int64_t epoch_steps_ = 0;
  int64_t last_checkpoint_ = 0;
  std::string best_in_memory_;  // Module::save bytes, without a store
  bool has_best_ = false;
};

Loop::Loop(const TrainLoopSpec& spec, CheckpointStore* checkpoints)
    : spec_(spec), checkpoints_(checkpoints), optimizer_(spec.optimizer) {
  TORCH_CHECK(spec.model != nullptr && spec.train_loss,
              "RunTrainLoop: ",
              spec.name,
              " needs a model and a train_loss");
  result_.steps_per_epoch = StepsPerEpoch(spec);
  result_.total_steps =
      spec.steps > 0 ? spec.steps : spec.epochs * result_.steps_per_epoch;
  if (optimizer_ == nullptr)
    optimizer_ =
        MakeAdamW(spec.model->parameters(), spec.lr, spec.weight_decay);
}

void Loop::Resume() {
  if (checkpoints_ == nullptr) return;
  const auto last = checkpoints_->LatestStep();
  if (!last) return;
  const std::string path = checkpoints_->PathFor(*last).string();
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  const int64_t seed = ReadInt(archive, "seed");
  const int64_t num_samples = ReadInt(archive, "num_samples");
  if (static_cast<uint64_t>(seed) != spec_.seed ||
      num_samples != spec_.num_samples) {
    throw InputError(path,
                     "checkpoint",
                     "made with seed " + std::to_string(seed) + " on " +
                         std::to_string(num_samples) +
                         " samples, this run has seed " +
                         std::to_string(spec_.seed) + " and " +
                         std::to_string(spec_.num_samples));
  }
  torch::serialize::InputArchive model_archive;
  archive.read("model", model_archive);
  spec_.model->load(model_archive);
  optimizer_->Load(&archive);
  result_.resumed_from_step = ReadInt(archive, "step");
  last_checkpoint_ = result_.resumed_from_step;
  history_ = History::FromJson(ReadJson(path + ".json"));
  has_best_ = history_.best_epoch >= 0 && spec_.val_loss;
  LOG(INFO) << spec_.name << ": resumed from step " << result_.resumed_from_step
            << " of " << result_.total_steps;
}

std::vector<int64_t> Loop::Indices(int64_t step) {
  if (spec_.sample) return spec_.sample(step);
  const int64_t n = result_.steps_per_epoch;
  const int64_t epoch = step / n;
  if (epoch != permutation_epoch_) {
    permutation_ = EpochPermutation(spec_.num_samples, spec_.seed, epoch);
    permutation_epoch_ = epoch;
  }
  const int64_t begin = (step % n) * spec_.batch_size;
  const int64_t end = std::min(spec_.num_samples, begin + spec_.batch_size);
  return std::vector<int64_t>(permutation_.begin() + begin,
                              permutation_.begin() + end);
}

double Loop::TrainStep(int64_t step) {
  const std::vector<int64_t> indices = Indices(step);
  StepSeeds seeds;
  if (spec_.step_seeds) {
    seeds = spec_.step_seeds(step);
  } else {
    seeds.torch = seeds.rng = StepSeed(spec_.seed, step);
  }
  if (seeds.seed_torch) torch::manual_seed(seeds.torch);
  std::mt19937_64 rng(seeds.rng);
  optimizer_->ZeroGrad();
  const torch::Tensor loss = spec_.train_loss(indices, &rng);
  loss.backward();
  AllReduceGradients(*spec_.model);
  optimizer_->Step(step);
  return loss.item<double>();
}

// Module::save of the model, to best.pt in the store or into memory.
void Loop::KeepBest() {
  torch::serialize::OutputArchive archive;
  spec_.model->save(archive);
  if (checkpoints_ != nullptr) {
    const std::string path = (checkpoints_->dir() / "best.pt").string();
    const std::string tmp = TempPathFor(path);
    archive.save_to(tmp);
    CommitFile(tmp, path);
  } else {
    std::ostringstream bytes;
    archive.save_to(bytes);
    best_in_memory_ = bytes.str();
  }
  has_best_ = true;
}

void Loop::LoadBest() {
  if (!has_best_) return;
  torch::serialize::InputArchive archive;
  if (checkpoints_ != nullptr) {
    archive.load_from((checkpoints_->dir() / "best.pt").string());
  } else {
    std::istringstream bytes(best_in_memory_);
    archive.load_from(bytes);
  }
  spec_.model->load(archive);
}

void Loop::SaveCheckpoint(int64_t step) {
  last_checkpoint_ = step;
  // The history first, then the checkpoint that refers to it.
  WriteJson(checkpoints_->PathFor(step).string() + ".json", history_.ToJson());
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive model_archive;
  spec_.model->save(model_archive);
  archive.write("model", model_archive);
  optimizer_->Save(&archive);
  archive.write("step", c10::IValue(step));
  archive.write("seed", c10::IValue(static_cast<int64_t>(spec_.seed)));
  archive.write("num_samples", c10::IValue(spec_.num_samples));
  archive.save_to(checkpoints_->TempPathFor(step).string());
  checkpoints_->Commit(step);
}

// `step` steps are done and step − 1 ended an epoch.
void Loop::EndEpoch(int64_t step) {
  const int64_t epoch = (step - 1) / result_.steps_per_epoch;
  double val_loss = std::nan("");
  if (spec_.val_loss) {
    torch::NoGradGuard no_grad;
    spec_.model->eval();
    val_loss = spec_.val_loss();
    spec_.model->train();
  }
  const double train_loss = epoch_loss_ / static_cast<double>(epoch_steps_);
  // NaN is written as null: keep it null in memory too, so that a resumed
  // history (read back from JSON) compares equal to an uninterrupted one.
  history_.epochs.push_back(
      {{"epoch", epoch},
       {"steps", step},
       {"train_loss", train_loss},
       {"val_loss", std::isnan(val_loss) ? Json(nullptr) : Json(val_loss)}});
  // Without validation figures the last epoch is kept.
  const double score =
      std::isnan(val_loss) ? -static_cast<double>(epoch) : val_loss;
  if (score < history_.best_val) {
    history_.best_val = score;
    history_.best_epoch = epoch;
    if (spec_.val_loss) KeepBest();
  }
  VLOG(1) << spec_.name << " epoch " << epoch << ": step " << step << "/"
          << result_.total_steps << ", train loss " << train_loss
          << ", val loss " << val_loss
          << (spec_.epoch_note ? spec_.epoch_note(step) : std::string());
  const bool checkpoint_now =
      step == result_.total_steps ||
      step - last_checkpoint_ >= spec_.checkpoint_min_steps;
  if (checkpoints_ != nullptr && checkpoint_now) SaveCheckpoint(step);
  epoch_loss_ = 0;
  epoch_steps_ = 0;
}

TrainLoopResult Loop::Run() {
  Resume();
  spec_.model->train();
  Progress progress(spec_.name, result_.total_steps, 10.0, "steps");
  progress.Update(result_.resumed_from_step);
  for (int64_t step = result_.resumed_from_step; step < result_.total_steps;) {
    const double loss = TrainStep(step);
    result_.step_losses.push_back(loss);
    epoch_loss_ += loss;
    ++epoch_steps_;
    ++step;
    progress.Update(step);
    if (step % result_.steps_per_epoch == 0 || step == result_.total_steps)
      EndEpoch(step);
  }
  result_.seconds = progress.ElapsedSeconds();
  progress.Finish();
  const int64_t ran = result_.total_steps - result_.resumed_from_step;
  result_.seconds_per_step =
      ran > 0 ? result_.seconds / static_cast<double>(ran) : 0.0;
  LoadBest();
  result_.epochs = history_.epochs;
  result_.kept_epoch = history_.best_epoch;
  LOG(INFO) << spec_.name << ": kept epoch " << result_.kept_epoch << ", "
            << result_.seconds_per_step << " s per step";
  return result_;
}

}  // namespace

std::vector<int64_t> EpochPermutation(int64_t num_samples,
                                      uint64_t seed,
                                      int64_t epoch) {
  std::vector<int64_t> order(static_cast<size_t>(num_samples));
  for (int64_t i = 0; i < num_samples; ++i) order[i] = i;
  std::mt19937_64 rng(seed + static_cast<uint64_t>(epoch));
  for (int64_t i = num_samples - 1; i > 0; --i) {
    const auto j =
        static_cast<int64_t>(UniformBelow(&rng, static_cast<uint64_t>(i) + 1));
    std::swap(order[i], order[j]);
  }
  return order;
}

uint64_t StepSeed(uint64_t seed, int64_t step) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(step) +
               0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::unique_ptr<TrainOptimizer> MakeAdamW(std::vector<torch::Tensor> parameters,
                                          double lr,
                                          double weight_decay) {
  return std::make_unique<AdamWOptimizer>(
      std::move(parameters), lr, weight_decay);
}

int64_t StepsPerEpoch(const TrainLoopSpec& spec) {
  TORCH_CHECK(spec.num_samples > 0 && spec.batch_size > 0,
              "RunTrainLoop: ",
              spec.name,
              ": expected num_samples > 0 and batch_size > 0, got ",
              spec.num_samples,
              " and ",
              spec.batch_size);
  if (spec.drop_last) {
    TORCH_CHECK(spec.num_samples >= spec.batch_size,
                "RunTrainLoop: ",
                spec.name,
                ": drop_last with fewer samples than a batch");
    return spec.num_samples / spec.batch_size;
  }
  return (spec.num_samples + spec.batch_size - 1) / spec.batch_size;
}

TrainLoopResult RunTrainLoop(const TrainLoopSpec& spec,
                             CheckpointStore* checkpoints) {
  Loop loop(spec, checkpoints);
  return loop.Run();
}

Json TrainHistoryJson(const TrainLoopResult& r,
                      int64_t parameters,
                      int64_t train_clips,
                      int64_t val_clips) {
  return {{"epochs", r.epochs},
          {"kept_epoch", r.kept_epoch},
          {"parameters", parameters},
          {"train_clips", train_clips},
          {"val_clips", val_clips},
          {"steps", r.total_steps},
          {"steps_per_epoch", r.steps_per_epoch}};
}

StageReport TrainedStageReport(const TrainLoopResult& r,
                               int64_t parameters,
                               int64_t train_clips,
                               std::vector<std::string> outputs) {
  StageReport report;
  report.outputs = std::move(outputs);
  report.num_items = r.total_steps;
  const Json& last = r.epochs.back();
  report.summary = {{"final_train_loss", last["train_loss"]},
                    {"final_val_loss", last["val_loss"]},
                    {"first_train_loss", r.epochs.front()["train_loss"]},
                    {"kept_epoch", r.kept_epoch},
                    {"parameters", parameters},
                    {"train_clips", train_clips}};
  report.timing = {{"seconds_per_step", r.seconds_per_step},
                   {"resumed_from_step", r.resumed_from_step}};
  return report;
}

}  // namespace comand::torch_stages
