#include "stages/pae/pae_stage.h"

#include <cmath>
#include <filesystem>

#include <glog/logging.h>
#include <torch/serialize.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage.h"
#include "stages/nn/torch_runtime.h"
#include "stages/pae/torch/pae_data.h"
#include "stages/pae/torch/pae_model.h"
#include "stages/pae/torch/pae_stage.h"
#include "stages/pae/torch/pae_train.h"

namespace comand::torch_stages {
namespace {
namespace fs = std::filesystem;

constexpr int64_t kEvalBatch = 256;

struct EvalResult {
  double mse =
      std::nan("");  // mean squared error per element (normalised units)
  double joint_mm =
      std::nan("");  // mean joint-position error in joint space (mm)
};

// The reconstruction error over the windows `indices` of `set`, in one pass:
// the MSE over all elements, and in joint space the RIC dims 4..66 (21
// root-relative joints, models.md §0) denormalised with the store's Std, per
// joint the Euclidean error averaged over joints, frames and windows.
EvalResult Evaluate(PeriodicAutoencoder model,
                    const PaeData& data,
                    const stages::WindowSet& set,
                    const std::vector<int64_t>& indices,
                    torch::Device device) {
  EvalResult r;
  if (indices.empty()) return r;
  torch::NoGradGuard no_grad;
  model->eval();
  const Eigen::VectorXf ric_std = data.store.std.segment(4, 63);
  const torch::Tensor scale =
      torch::from_blob(
          const_cast<float*>(ric_std.data()), {1, 63, 1}, torch::kFloat32)
          .clone()
          .to(device);
  double squared = 0, joint = 0;
  int64_t elements = 0, joints = 0;
  for (size_t b = 0; b < indices.size(); b += kEvalBatch) {
    const std::vector<int64_t> chunk(
        indices.begin() + b,
        indices.begin() + std::min(indices.size(), b + kEvalBatch));
    const torch::Tensor x = data.Gather(set, chunk, device);
    const torch::Tensor err = model->forward(x).reconstruction - x;
    squared += err.pow(2).sum().item<double>();
    elements += x.numel();
    const torch::Tensor metres = err.slice(1, 4, 67) * scale;
    const torch::Tensor per_joint =
        metres.reshape({x.size(0), 21, 3, x.size(2)}).pow(2).sum(2).sqrt();
    joint += per_joint.sum().item<double>();
    joints += per_joint.numel();
  }
  model->train();
  r.mse = squared / static_cast<double>(elements);
  r.joint_mm = 1000.0 * joint / static_cast<double>(joints);
  return r;
}

// Latent windows of the validation motions.
std::vector<int64_t> ValidationWindows(const PaeData& data) {
  std::vector<int64_t> out;
  for (int64_t i = 0; i < data.latent.size(); ++i) {
    if (data.store.motions[data.latent.motion[i]].split == stages::Split::kVal)
      out.push_back(i);
  }
  return out;
}

void SaveModel(PeriodicAutoencoder model, const fs::path& path) {
  const std::string tmp = TempPathFor(path.string());
  torch::save(model, tmp);
  CommitFile(tmp, path.string());
}

// Training history beside a checkpoint: epochs so far and the best epoch.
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
    h.best_val = j.at("best_val").get<double>();
    h.best_epoch = j.at("best_epoch").get<int64_t>();
    return h;
  }
};

}  // namespace

StageReport RunPaeStage(const RunContext& ctx) {
  const stages::PaeOptions options = PaeOptionsOf(ctx);
  const torch::Device device = ParseDevice(ctx.config_path, ctx.device);
  const PaeData data = LoadPaeData(ctx, options);
  const int64_t num_train = data.train.size();
  if (num_train == 0)
    throw InputError(ctx.config_path,
                     "windows",
                     "no training windows (is the train split empty?)");
  const std::vector<int64_t> val = ValidationWindows(data);
  if (val.empty())
    LOG(WARNING) << "pae: no validation motions; the last epoch is kept and "
                    "val_loss is null";

  torch::manual_seed(ctx.seed);
  PeriodicAutoencoder model(options);
  model->to(device);
  PaeTrainer trainer(model, options, num_train, ctx.seed);
  CheckpointStore& ckpt = *ctx.checkpoints;
  const fs::path best_path = ckpt.dir() / "best.pt";
  History history;
  if (const auto last = ckpt.LatestStep()) {
    trainer.Load(ckpt.PathFor(*last).string());
    history =
        History::FromJson(ReadJson(ckpt.PathFor(*last).string() + ".json"));
    LOG(INFO) << "pae: resumed from step " << trainer.StepIndex() << " of "
              << trainer.TotalSteps();
  }
  int64_t parameters = 0;
  for (const auto& p : model->parameters()) parameters += p.numel();
  LOG(INFO) << "pae: " << parameters << " parameters, " << num_train
            << " training windows, " << val.size() << " validation windows, "
            << trainer.TotalSteps() << " steps (" << trainer.StepsPerEpoch()
            << " per epoch)";

  Progress progress("pae", trainer.TotalSteps());
  progress.Update(trainer.StepIndex());
  const int64_t resumed_at = trainer.StepIndex();
  double epoch_loss = 0;
  int64_t epoch_steps = 0;
  while (!trainer.Done()) {
    const std::vector<int64_t> idx = trainer.BatchIndices();
    epoch_loss +=
        trainer.TrainStep(data.Gather(data.train, idx, device)).item<double>();
    ++epoch_steps;
    progress.Update(trainer.StepIndex());
    const bool epoch_end =
        trainer.StepIndex() % trainer.StepsPerEpoch() == 0 || trainer.Done();
    if (!epoch_end) continue;
    const int64_t epoch = (trainer.StepIndex() - 1) / trainer.StepsPerEpoch();
    const double val_loss = Evaluate(model, data, data.latent, val, device).mse;
    const double train_loss = epoch_loss / static_cast<double>(epoch_steps);
    history.epochs.push_back({{"epoch", epoch},
                              {"steps", trainer.StepIndex()},
                              {"train_loss", train_loss},
                              {"val_loss", val_loss}});
    // Without validation windows the last epoch is kept.
    const double score =
        std::isnan(val_loss) ? -static_cast<double>(epoch) : val_loss;
    if (score < history.best_val) {
      history.best_val = score;
      history.best_epoch = epoch;
      SaveModel(model, best_path);
    }
    LOG(INFO) << "pae epoch " << epoch << ": step " << trainer.StepIndex()
              << "/" << trainer.TotalSteps() << ", train loss " << train_loss
              << ", val loss " << val_loss << ", lr " << trainer.Schedule().lr;
    // History first, then the checkpoint that refers to it.
    const int64_t step = trainer.StepIndex();
    WriteJson(ckpt.PathFor(step).string() + ".json", history.ToJson());
    trainer.Save(ckpt.TempPathFor(step).string());
    ckpt.Commit(step);
    epoch_loss = 0;
    epoch_steps = 0;
  }
  const double seconds = progress.ElapsedSeconds();
  progress.Finish();

  torch::load(model, best_path.string());
  SaveModel(model, ctx.stage_dir / "model.pt");
  const double joint_error_mm =
      Evaluate(model, data, data.latent, val, device).joint_mm;
  LOG(INFO) << "pae: kept epoch " << history.best_epoch
            << ", validation joint error " << joint_error_mm << " mm";
  const Json& last = history.epochs.back();
  Json train = {{"epochs", history.epochs},
                {"kept_epoch", history.best_epoch},
                {"parameters", parameters},
                {"train_windows", num_train},
                {"val_windows", val.size()},
                {"steps", trainer.TotalSteps()},
                {"val_joint_error_mm", joint_error_mm}};
  WriteJson((ctx.stage_dir / "train.json").string(), train);

  StageReport report;
  report.outputs = {"model.pt", "train.json"};
  report.num_items = trainer.TotalSteps();
  report.summary = {{"final_train_loss", last["train_loss"]},
                    {"final_val_loss", last["val_loss"]},
                    {"kept_epoch", history.best_epoch},
                    {"val_joint_error_mm", joint_error_mm},
                    {"parameters", parameters},
                    {"train_windows", num_train}};
  const int64_t ran = trainer.TotalSteps() - resumed_at;
  report.timing = {{"seconds_per_step", ran > 0 ? seconds / ran : 0.0},
                   {"resumed_from_step", resumed_at}};
  return report;
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(pae, ::comand::torch_stages::RunPaeStage)
