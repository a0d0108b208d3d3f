#include "stages/nn/train_loop.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glog/logging.h>
#include <torch/optim/adamw.h>
#include <torch/serialize.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/logging.h"
#include "stages/pae/torch/pae_train.h"

namespace comand::torch_stages {
namespace {
namespace fs = std::filesystem;

int64_t ReadInt(torch::serialize::InputArchive& archive,
                const std::string& key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toInt();
}

std::string StateKey(const torch::Tensor& p) {
  return c10::guts::to_string(p.unsafeGetTensorImpl());
}

void SaveModule(const torch::nn::Module& module, const std::string& path) {
  torch::serialize::OutputArchive archive;
  module.save(archive);
  const std::string tmp = TempPathFor(path);
  archive.save_to(tmp);
  CommitFile(tmp, path);
}

void LoadModule(torch::nn::Module* module, const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  module->load(archive);
}

// Model, AdamW state (by parameter position: plain keys, so the same state
// gives the same bytes), step, seed and training-set size.
void SaveCheckpoint(const TrainLoopSpec& spec,
                    torch::optim::AdamW& optimizer,
                    int64_t step,
                    const std::string& path) {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive model_archive;
  spec.model->save(model_archive);
  archive.write("model", model_archive);
  const auto params = spec.model->parameters();
  for (size_t i = 0; i < params.size(); ++i) {
    const auto it = optimizer.state().find(StateKey(params[i]));
    if (it == optimizer.state().end()) continue;
    const auto& s =
        static_cast<const torch::optim::AdamWParamState&>(*it->second);
    const std::string k = "adam/" + std::to_string(i) + "/";
    archive.write(k + "step", c10::IValue(s.step()));
    archive.write(k + "exp_avg", s.exp_avg().cpu());
    archive.write(k + "exp_avg_sq", s.exp_avg_sq().cpu());
  }
  archive.write("step", c10::IValue(step));
  archive.write("seed", c10::IValue(static_cast<int64_t>(spec.seed)));
  archive.write("num_samples", c10::IValue(spec.num_samples));
  archive.save_to(path);
}

int64_t LoadCheckpoint(const TrainLoopSpec& spec,
                       torch::optim::AdamW* optimizer,
                       const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  const int64_t seed = ReadInt(archive, "seed");
  const int64_t num_samples = ReadInt(archive, "num_samples");
  if (static_cast<uint64_t>(seed) != spec.seed ||
      num_samples != spec.num_samples) {
    throw InputError(path,
                     "checkpoint",
                     "made with seed " + std::to_string(seed) + " on " +
                         std::to_string(num_samples) +
                         " samples, this run has seed " +
                         std::to_string(spec.seed) + " and " +
                         std::to_string(spec.num_samples));
  }
  torch::serialize::InputArchive model_archive;
  archive.read("model", model_archive);
  spec.model->load(model_archive);  // keeps the parameters' identity
  const auto params = spec.model->parameters();
  optimizer->state().clear();
  for (size_t i = 0; i < params.size(); ++i) {
    const std::string k = "adam/" + std::to_string(i) + "/";
    c10::IValue step_value;
    if (!archive.try_read(k + "step", step_value)) continue;
    torch::Tensor exp_avg, exp_avg_sq;
    archive.read(k + "exp_avg", exp_avg);
    archive.read(k + "exp_avg_sq", exp_avg_sq);
    auto state = std::make_unique<torch::optim::AdamWParamState>();
    state->step(step_value.toInt());
    state->exp_avg(exp_avg.to(params[i].device()).contiguous());
    state->exp_avg_sq(exp_avg_sq.to(params[i].device()).contiguous());
    optimizer->state()[StateKey(params[i])] = std::move(state);
  }
  return ReadInt(archive, "step");
}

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
    h.best_val = j.at("best_val").is_number() ? j.at("best_val").get<double>()
                                              : INFINITY;
    h.best_epoch = j.at("best_epoch").get<int64_t>();
    return h;
  }
};

}  // namespace

uint64_t StepSeed(uint64_t seed, int64_t step) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(step) +
               0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

TrainLoopResult RunTrainLoop(const TrainLoopSpec& spec, CheckpointStore* ckpt) {
  TORCH_CHECK(spec.num_samples > 0 && spec.batch_size > 0,
              "RunTrainLoop: no training samples");
  TrainLoopResult r;
  r.steps_per_epoch =
      (spec.num_samples + spec.batch_size - 1) / spec.batch_size;
  r.total_steps = spec.steps > 0 ? spec.steps : spec.epochs * r.steps_per_epoch;
  torch::optim::AdamW optimizer(
      spec.model->parameters(),
      torch::optim::AdamWOptions(spec.lr).weight_decay(spec.weight_decay));
  const fs::path best_path = ckpt->dir() / "best.pt";
  History history;
  int64_t step = 0;
  if (const auto last = ckpt->LatestStep()) {
    step = LoadCheckpoint(spec, &optimizer, ckpt->PathFor(*last).string());
    history =
        History::FromJson(ReadJson(ckpt->PathFor(*last).string() + ".json"));
    LOG(INFO) << spec.name << ": resumed from step " << step << " of "
              << r.total_steps;
  }
  r.resumed_from_step = step;
  spec.model->train();
  Progress progress(spec.name, r.total_steps);
  progress.Update(step);
  std::vector<int64_t> permutation;
  int64_t permutation_epoch = -1;
  double epoch_loss = 0;
  int64_t epoch_steps = 0;
  while (step < r.total_steps) {
    const int64_t epoch = step / r.steps_per_epoch;
    if (epoch != permutation_epoch) {
      permutation = EpochPermutation(spec.num_samples, spec.seed, epoch);
      permutation_epoch = epoch;
    }
    const int64_t begin = (step % r.steps_per_epoch) * spec.batch_size;
    const int64_t end = std::min(spec.num_samples, begin + spec.batch_size);
    const std::vector<int64_t> idx(permutation.begin() + begin,
                                   permutation.begin() + end);
    const uint64_t step_seed = StepSeed(spec.seed, step);
    torch::manual_seed(step_seed);
    std::mt19937_64 rng(step_seed);
    optimizer.zero_grad();
    const torch::Tensor loss = spec.train_loss(idx, &rng);
    loss.backward();
    optimizer.step();
    epoch_loss += loss.item<double>();
    ++epoch_steps;
    ++step;
    progress.Update(step);
    const bool epoch_end =
        step % r.steps_per_epoch == 0 || step == r.total_steps;
    if (!epoch_end) continue;
    double val_loss;
    {
      torch::NoGradGuard no_grad;
      spec.model->eval();
      val_loss = spec.val_loss();
      spec.model->train();
    }
    const double train_loss = epoch_loss / static_cast<double>(epoch_steps);
    history.epochs.push_back({{"epoch", epoch},
                              {"steps", step},
                              {"train_loss", train_loss},
                              {"val_loss", val_loss}});
    const double score =
        std::isnan(val_loss) ? -static_cast<double>(epoch) : val_loss;
    if (score < history.best_val) {
      history.best_val = score;
      history.best_epoch = epoch;
      SaveModule(*spec.model, best_path.string());
    }
    VLOG(1) << spec.name << " epoch " << epoch << ": step " << step << "/"
            << r.total_steps << ", train loss " << train_loss << ", val loss "
            << val_loss;
    WriteJson(ckpt->PathFor(step).string() + ".json", history.ToJson());
    SaveCheckpoint(spec, optimizer, step, ckpt->TempPathFor(step).string());
    ckpt->Commit(step);
    epoch_loss = 0;
    epoch_steps = 0;
  }
  const double seconds = progress.ElapsedSeconds();
  progress.Finish();
  const int64_t ran = r.total_steps - r.resumed_from_step;
  r.seconds_per_step = ran > 0 ? seconds / static_cast<double>(ran) : 0.0;
  LoadModule(spec.model.get(), best_path.string());
  r.epochs = history.epochs;
  r.kept_epoch = history.best_epoch;
  LOG(INFO) << spec.name << ": kept epoch " << r.kept_epoch;
  return r;
}

}  // namespace comand::torch_stages
