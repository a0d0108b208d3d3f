#include "stages/l2m/l2m_stage.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>
#include <torch/serialize.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/stage.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/l2m/torch/l2m_stage.h"
#include "stages/nn/torch_runtime.h"
#include "stages/nn/train_loop.h"
#include "stages/windows/windows.h"

namespace comand::torch_stages {
namespace {

constexpr int64_t kMinFrames = 40, kMaxFramesExclusive = 200;
constexpr int64_t kMotionDims = stages::kMotionFeatureDims;

// The store's normalised motion features x̃ [N, 67] of every motion.
std::vector<RowMatrixXf> NormalisedFeatures(const stages::MotionStore& s) {
  std::vector<RowMatrixXf> out;
  out.reserve(s.motions.size());
  const Eigen::RowVectorXf mean = s.mean.head(kMotionDims).transpose();
  const Eigen::RowVectorXf std = s.std.head(kMotionDims).transpose();
  for (const auto& m : s.motions) {
    out.push_back(
        ((m.features.leftCols(kMotionDims).rowwise() - mean).array().rowwise() /
         std.array())
            .matrix());
  }
  return out;
}

struct L2mData {
  stages::MotionStore store;
  LatentTable latents;
  std::vector<RowMatrixXf> features;
  std::vector<DualClip> train, val;
};

// A padded batch of `clips[idx]`. Training (rng != nullptr): a clip longer
// than max_frames is cropped at a random multiple of 20 frames and its
// latents blanked with probability blank_p; otherwise crops start at 0.
L2mBatch MakeBatch(const L2mData& d,
                   const std::vector<DualClip>& clips,
                   const std::vector<int64_t>& idx,
                   int64_t max_frames,
                   double blank_p,
                   std::mt19937_64* rng,
                   torch::Device device) {
  const int64_t b = static_cast<int64_t>(idx.size()), c = d.latents.dim();
  const int64_t max_j = stages::NumLatents(max_frames);
  struct Crop {
    int64_t frame0, frames, latent0, latents;
  };
  std::vector<Crop> crops;
  int64_t n_max = 0, j_max = 0;
  for (int64_t i : idx) {
    const DualClip& clip = clips[i];
    Crop crop{0, clip.frames, 0, clip.latents};
    if (clip.frames > max_frames) {
      crop.frames = max_frames;
      crop.latents = std::min(max_j, clip.latents);
      const int64_t k_max = std::max<int64_t>(
          0,
          std::min((clip.frames - max_frames) / kFramesPerSecond,
                   clip.latents - crop.latents));
      const int64_t k =
          rng ? std::uniform_int_distribution<int64_t>(0, k_max)(*rng) : 0;
      crop.frame0 = kFramesPerSecond * k;
      crop.latent0 = k;
    }
    n_max = std::max(n_max, crop.frames);
    j_max = std::max(j_max, crop.latents);
    crops.push_back(crop);
  }
  torch::Tensor motion = torch::zeros({b, n_max, kMotionDims});
  torch::Tensor motion_valid = torch::zeros({b, n_max}, torch::kBool);
  torch::Tensor latents = torch::zeros({b, j_max, c});
  torch::Tensor latent_valid = torch::zeros({b, j_max}, torch::kBool);
  float* m = motion.data_ptr<float>();
  float* l = latents.data_ptr<float>();
  bool* mv = motion_valid.data_ptr<bool>();
  bool* lv = latent_valid.data_ptr<bool>();
  for (int64_t s = 0; s < b; ++s) {
    const DualClip& clip = clips[idx[s]];
    const Crop& crop = crops[s];
    const RowMatrixXf& f = d.features[clip.motion];
    std::copy(f.data() + crop.frame0 * kMotionDims,
              f.data() + (crop.frame0 + crop.frames) * kMotionDims,
              m + s * n_max * kMotionDims);
    std::fill(mv + s * n_max, mv + s * n_max + crop.frames, true);
    const float* src =
        d.latents.norm.data() + (clip.latent_begin + crop.latent0) * c;
    std::copy(src, src + crop.latents * c, l + s * j_max * c);
    std::fill(lv + s * j_max, lv + s * j_max + crop.latents, true);
  }
  if (rng != nullptr && blank_p > 0) {
    const torch::Tensor blank = torch::from_blob(
        const_cast<float*>(d.latents.blank.data()), {c}, torch::kFloat32);
    ApplyBlanks(&latents, latent_valid, blank, blank_p, rng);
  }
  L2mBatch batch;
  batch.latents = latents.to(device);
  batch.latent_valid = latent_valid.to(device);
  batch.motion = motion.to(device);
  batch.motion_valid = motion_valid.to(device);
  return batch;
}

// The validation loss SL1(D(E_lat(l)), x) over the validation clips,
// weighted by valid frames; NaN without validation clips.
double L2mValidationLoss(L2mModel& model,
                         const L2mData& d,
                         const stages::L2mOptions& options,
                         torch::Device device) {
  if (d.val.empty()) return std::nan("");
  double sum = 0, count = 0;
  for (size_t b = 0; b < d.val.size();
       b += static_cast<size_t>(options.batch_size)) {
    std::vector<int64_t> idx;
    for (size_t i = b;
         i <
         std::min(d.val.size(), b + static_cast<size_t>(options.batch_size));
         ++i)
      idx.push_back(static_cast<int64_t>(i));
    const L2mBatch batch =
        MakeBatch(d, d.val, idx, options.max_frames, 0, nullptr, device);
    const double w = batch.motion_valid.sum().item<double>();
    sum += w * MaskedSmoothL1(
                   model->Decode(
                       batch.latents, batch.latent_valid, batch.motion_valid),
                   batch.motion,
                   batch.motion_valid)
                   .item<double>();
    count += w;
  }
  return sum / count;
}

// L2M's pieces of the training loop: AdamW, the loss of a cropped and
// blanked batch, the validation loss.
TrainLoopSpec L2mLoopSpec(L2mModel model,
                          const stages::L2mOptions& options,
                          const L2mData& d,
                          uint64_t seed,
                          torch::Device device) {
  TrainLoopSpec spec;
  spec.name = "l2m";
  spec.model = model.ptr();
  spec.num_samples = static_cast<int64_t>(d.train.size());
  spec.batch_size = options.batch_size;
  spec.epochs = options.epochs;
  spec.steps = options.steps;
  spec.seed = seed;
  spec.lr = options.lr;
  spec.weight_decay = options.weight_decay;
  spec.train_loss = [model, &options, &d, device](
                        const std::vector<int64_t>& idx,
                        std::mt19937_64* rng) mutable {
    return model
        ->Loss(MakeBatch(d,
                         d.train,
                         idx,
                         options.max_frames,
                         options.blank_probability,
                         rng,
                         device))
        .total;
  };
  spec.val_loss = [model, &options, &d, device]() mutable {
    return L2mValidationLoss(model, d, options, device);
  };
  return spec;
}

}  // namespace

LatentTable ReadLatentTable(const std::string& path) {
  const Hdf5Reader r(path);
  LatentTable t;
  const std::vector<int64_t> shape = r.Shape("/afb_norm");
  if (shape.size() != 2)
    throw InputError(path, "/afb_norm", "expected a [R, 3C] matrix");
  t.norm = r.ReadMatrixF32("/afb_norm", shape[1]);
  const std::vector<float> mean = r.ReadF32("/afb_mean", {shape[1]});
  const std::vector<float> std = r.ReadF32("/afb_std", {shape[1]});
  t.mean = Eigen::Map<const Eigen::VectorXf>(mean.data(), shape[1]);
  t.std = Eigen::Map<const Eigen::VectorXf>(std.data(), shape[1]);
  t.blank = (-t.mean.array() / t.std.array()).matrix();
  t.motion_offset = r.ReadI64("/motion_offset");
  if (t.motion_offset.empty() || t.motion_offset.back() != shape[0])
    throw InputError(path, "/motion_offset", "does not cover /afb_norm");
  return t;
}

std::vector<DualClip> SelectClips(const stages::MotionStore& store,
                                  const LatentTable& latents,
                                  stages::Split split,
                                  const std::string& latents_path) {
  if (latents.motion_offset.size() != store.motions.size() + 1) {
    throw InputError(latents_path,
                     "/motion_offset",
                     "has " + std::to_string(latents.motion_offset.size()) +
                         " entries for " +
                         std::to_string(store.motions.size()) + " motions");
  }
  std::vector<DualClip> out;
  for (int m : store.IndicesOf(split)) {
    const auto& rec = store.motions[m];
    const int64_t n = rec.features.rows();
    if (n < kMinFrames || n >= kMaxFramesExclusive) continue;
    if (!rec.features.leftCols(kMotionDims).allFinite()) continue;
    DualClip c;
    c.motion = m;
    c.frames = n;
    c.latent_begin = latents.motion_offset[m];
    c.latents = latents.motion_offset[m + 1] - latents.motion_offset[m];
    if (c.latents != stages::NumLatents(n)) {
      throw InputError(latents_path,
                       "/motion_offset",
                       "motion " + rec.name + " has " +
                           std::to_string(c.latents) + " latents, expected " +
                           std::to_string(stages::NumLatents(n)));
    }
    out.push_back(c);
  }
  return out;
}

StageReport RunL2mStage(const RunContext& ctx) {
  const stages::L2mOptions options =
      stages::ReadL2mOptions(ctx.config->Section("l2m"));
  const torch::Device device = ParseDevice(ctx.config_path, ctx.device);
  L2mData d;
  d.store =
      stages::ReadMotionStore((ctx.InputDir("ingest") / "motions.h5").string());
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  d.latents = ReadLatentTable(latents_path);
  d.features = NormalisedFeatures(d.store);
  d.train =
      SelectClips(d.store, d.latents, stages::Split::kTrain, latents_path);
  d.val = SelectClips(d.store, d.latents, stages::Split::kVal, latents_path);
  if (d.train.empty())
    throw InputError(
        ctx.config_path, "l2m", "no training clips with 40 <= N < 200 frames");
  if (d.val.empty())
    LOG(WARNING) << "l2m: no validation clips; the last epoch is kept";

  torch::manual_seed(ctx.seed);
  L2mModel model(options, d.latents.dim(), kMotionDims);
  model->to(device);
  const int64_t parameters = CountParameters(*model);
  LOG(INFO) << "l2m: " << parameters << " parameters, " << d.train.size()
            << " training clips, " << d.val.size() << " validation clips";

  const TrainLoopResult r = RunTrainLoop(
      L2mLoopSpec(model, options, d, ctx.seed, device), ctx.checkpoints);

  model->to(torch::kCPU);
  const std::string tmp = TempPathFor((ctx.stage_dir / "model.pt").string());
  torch::save(model, tmp);
  CommitFile(tmp, (ctx.stage_dir / "model.pt").string());
  WriteJson((ctx.stage_dir / "model.json").string(), L2mModelJson(model));
  Json train = TrainHistoryJson(r,
                                parameters,
                                static_cast<int64_t>(d.train.size()),
                                static_cast<int64_t>(d.val.size()));
  train["latent_dim"] = d.latents.dim();
  train["val_loss_kind"] = "SL1(D(E_lat(l)), x) masked";
  WriteJson((ctx.stage_dir / "train.json").string(), train);
  return TrainedStageReport(r,
                            parameters,
                            static_cast<int64_t>(d.train.size()),
                            {"model.pt", "model.json", "train.json"});
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(l2m, ::comand::torch_stages::RunL2mStage)
