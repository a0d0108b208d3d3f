#include "stages/pae/pae_stage.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include <glog/logging.h>
#include <torch/serialize.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage.h"
#include "stages/nn/torch_runtime.h"
#include "stages/nn/train_loop.h"
#include "stages/nn/transformer_blocks.h"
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
// joint the Euclidean error averaged over joints, frames and windows (NaN
// when the input has no positions, pae.input velocity).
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
  const bool positions = data.channels.size() >= 67 && data.channels[66] == 66;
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
    if (!positions) continue;
    const torch::Tensor metres = err.slice(1, 4, 67) * scale;
    const torch::Tensor per_joint =
        metres.reshape({x.size(0), 21, 3, x.size(2)}).pow(2).sum(2).sqrt();
    joint += per_joint.sum().item<double>();
    joints += per_joint.numel();
  }
  model->train();
  r.mse = squared / static_cast<double>(elements);
  if (positions) r.joint_mm = 1000.0 * joint / static_cast<double>(joints);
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

// The PAE's pieces of the training loop: AdamWR and its cosine schedule,
// the MSE of a gathered batch, the validation MSE.
TrainLoopSpec PaeLoopSpec(PeriodicAutoencoder model,
                          const stages::PaeOptions& options,
                          const PaeData& data,
                          const std::vector<int64_t>& val,
                          uint64_t seed,
                          torch::Device device) {
  const int64_t num_train = data.train.size();
  TrainLoopSpec spec;
  spec.name = "pae";
  spec.model = model.ptr();
  spec.num_samples = num_train;
  spec.batch_size = options.batch_size;
  spec.epochs = options.epochs;
  spec.steps = options.steps;
  spec.seed = seed;
  spec.optimizer = std::make_shared<PaeAdamWR>(model, options, num_train);
  spec.step_seeds = PaeStepSeeds;
  spec.train_loss = [model, &options, &data, device](
                        const std::vector<int64_t>& idx,
                        std::mt19937_64* /*rng*/) mutable {
    return PaeLoss(
        model, data.Gather(data.train, idx, device), options.batch_size);
  };
  spec.val_loss = [model, &data, &val, device] {
    return Evaluate(model, data, data.latent, val, device).mse;
  };
  spec.epoch_note = [&options, num_train](int64_t steps_done) {
    std::ostringstream note;
    note << ", lr " << PaeScheduleAt(options, num_train, steps_done).lr;
    return note.str();
  };
  return spec;
}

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

  const uint64_t seed = options.seed > 0 ? options.seed : ctx.seed;
  torch::manual_seed(seed);
  PeriodicAutoencoder model(options);
  model->to(device);
  const int64_t parameters = CountParameters(*model);
  const TrainLoopSpec spec =
      PaeLoopSpec(model, options, data, val, seed, device);
  LOG(INFO) << "pae: " << parameters << " parameters, " << num_train
            << " training windows, " << val.size() << " validation windows, "
            << PaeTotalSteps(options, num_train) << " steps ("
            << StepsPerEpoch(spec) << " per epoch)";
  const TrainLoopResult r = RunTrainLoop(spec, ctx.checkpoints);

  SaveModel(model, ctx.stage_dir / "model.pt");
  const double joint_error_mm =
      Evaluate(model, data, data.latent, val, device).joint_mm;
  LOG(INFO) << "pae: validation joint error " << joint_error_mm << " mm";
  const Json train = {{"epochs", r.epochs},
                      {"kept_epoch", r.kept_epoch},
                      {"parameters", parameters},
                      {"train_windows", num_train},
                      {"val_windows", val.size()},
                      {"steps", r.total_steps},
                      {"val_joint_error_mm", joint_error_mm}};
  WriteJson((ctx.stage_dir / "train.json").string(), train);

  const Json& last = r.epochs.back();
  StageReport report;
  report.outputs = {"model.pt", "train.json"};
  report.num_items = r.total_steps;
  report.summary = {{"final_train_loss", last["train_loss"]},
                    {"final_val_loss", last["val_loss"]},
                    {"kept_epoch", r.kept_epoch},
                    {"val_joint_error_mm", joint_error_mm},
                    {"parameters", parameters},
                    {"train_windows", num_train}};
  report.timing = {{"seconds_per_step", r.seconds_per_step},
                   {"resumed_from_step", r.resumed_from_step}};
  return report;
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(pae, ::comand::torch_stages::RunPaeStage)
