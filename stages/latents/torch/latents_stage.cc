// The `latents` stage (declared in pae_stage.h).

#include "stages/latents/latents_stage.h"

#include <cmath>

#include <glog/logging.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/engine/stage.h"
#include "stages/nn/torch_runtime.h"
#include "stages/pae/torch/pae_data.h"
#include "stages/pae/torch/pae_model.h"
#include "stages/pae/torch/pae_stage.h"

namespace comand::torch_stages {
namespace {

constexpr int64_t kBatch = 256;

// Per-dimension mean and population std (floored at 1e-6) over the rows
// `rows` of `afb`, accumulated in double in row order.
void TrainingStats(const RowMatrixXf& afb,
                   const std::vector<int64_t>& rows,
                   Eigen::VectorXf* mean,
                   Eigen::VectorXf* std) {
  const int64_t d = afb.cols();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(d), sq = Eigen::VectorXd::Zero(d);
  for (int64_t r : rows) {
    const Eigen::VectorXd x = afb.row(r).transpose().cast<double>();
    sum += x;
  }
  const double n = std::max<double>(1.0, static_cast<double>(rows.size()));
  const Eigen::VectorXd m = sum / n;
  for (int64_t r : rows)
    sq += (afb.row(r).transpose().cast<double>() - m).array().square().matrix();
  *mean = m.cast<float>();
  *std = (sq / n).array().sqrt().max(1e-6).matrix().cast<float>();
}

// The latent windows of training motions, the rows the stats come from.
std::vector<int64_t> TrainRows(const PaeData& data) {
  std::vector<int64_t> train_rows;
  for (int64_t i = 0; i < static_cast<int64_t>(data.latent.size()); ++i) {
    if (data.store.motions[data.latent.motion[i]].split ==
        stages::Split::kTrain)
      train_rows.push_back(i);
  }
  return train_rows;
}

// Latent windows come in motion order: offsets [M + 1] give each motion's
// sequence of windows.
std::vector<int64_t> MotionOffsets(const PaeData& data) {
  const int64_t n = data.latent.size();
  const int64_t m = static_cast<int64_t>(data.store.motions.size());
  std::vector<int64_t> offset(m + 1, 0);
  for (int64_t i = 0; i < n; ++i) {
    CHECK(i == 0 || data.latent.motion[i] >= data.latent.motion[i - 1])
        << "latent windows out of motion order";
    ++offset[data.latent.motion[i] + 1];
  }
  for (int64_t k = 0; k < m; ++k) offset[k + 1] += offset[k];
  return offset;
}

}  // namespace

StageReport RunLatentsStage(const RunContext& ctx) {
  const stages::PaeOptions options = PaeOptionsOf(ctx);
  const torch::Device device = ParseDevice(ctx.config_path, ctx.device);
  const PaeData data = LoadPaeData(ctx, options);
  PeriodicAutoencoder model(options);
  torch::load(model, (ctx.InputDir("pae") / "model.pt").string());
  model->to(device);
  model->eval();
  torch::NoGradGuard no_grad;

  const int64_t n = data.latent.size(), c = options.latent_channels;
  RowMatrixXf afb(n, 3 * c), phase(n, c);
  Progress progress("latents", n);
  for (int64_t b = 0; b < n; b += kBatch) {
    std::vector<int64_t> idx;
    for (int64_t i = b; i < std::min(n, b + kBatch); ++i) idx.push_back(i);
    const PaeParameters p =
        model->Encode(data.Gather(data.latent, idx, device));
    const torch::Tensor l = torch::cat({p.amplitude, p.frequency, p.offset}, 1)
                                .to(torch::kCPU)
                                .contiguous();
    const torch::Tensor ph = p.phase.to(torch::kCPU).contiguous();
    afb.middleRows(b, idx.size()) =
        Eigen::Map<const RowMatrixXf>(l.data_ptr<float>(), idx.size(), 3 * c);
    phase.middleRows(b, idx.size()) =
        Eigen::Map<const RowMatrixXf>(ph.data_ptr<float>(), idx.size(), c);
    progress.Update(b + static_cast<int64_t>(idx.size()));
  }
  progress.Finish();
  if (!afb.allFinite())
    throw InputError(
        ctx.config_path, "latents", "the PAE produced non-finite latents");

  const std::vector<int64_t> train_rows = TrainRows(data);
  if (train_rows.empty())
    throw InputError(
        ctx.config_path, "latents", "no training motions to normalise with");
  Eigen::VectorXf mean, std;
  TrainingStats(afb, train_rows, &mean, &std);
  const RowMatrixXf afb_norm =
      ((afb.rowwise() - mean.transpose()).array().rowwise() /
       std.transpose().array())
          .matrix();

  const std::vector<int64_t> offset = MotionOffsets(data);

  Hdf5Writer w((ctx.stage_dir / "latents.h5").string());
  w.WriteMatrix("/afb", afb);
  w.WriteMatrix("/afb_norm", afb_norm);
  w.WriteF32("/afb_mean", {3 * c}, mean.data());
  w.WriteF32("/afb_std", {3 * c}, std.data());
  w.WriteMatrix("/phase", phase);
  w.WriteVector("/window_motion", data.latent.motion);
  w.WriteVector("/window_centre", data.latent.centre);
  w.WriteVector("/window_clamped", data.latent.clamped);
  w.WriteVector("/motion_offset", offset);
  w.SetAttribute("/", "latent_channels", std::to_string(c));
  w.Commit();

  StageReport report;
  report.outputs = {"latents.h5"};
  report.num_items = n;
  const Eigen::VectorXf f_mean = afb.middleCols(c, c).colwise().mean();
  report.summary = {{"latent_windows", n},
                    {"training_latents", train_rows.size()},
                    {"latent_dims", 3 * c},
                    {"mean_frequency_hz",
                     std::vector<float>(f_mean.data(), f_mean.data() + c)}};
  return report;
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(latents, ::comand::torch_stages::RunLatentsStage)
