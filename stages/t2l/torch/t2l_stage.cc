#include "stages/t2l/t2l_stage.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/stage.h"
#include "stages/l2m/torch/l2m_stage.h"
#include "stages/nn/torch_runtime.h"
#include "stages/nn/train_loop.h"
#include "stages/t2l/torch/t2l_model.h"
#include "stages/t2l/torch/t2l_stage.h"
#include "stages/windows/windows.h"

namespace comand::torch_stages {
namespace {

// One usable caption of a clip: its codes and its latent run.
struct CaptionTarget {
  std::vector<int64_t> codes;
  int64_t latent0 = 0, latents = 0;  // relative to the clip's first latent
};

struct T2lClip {
  DualClip clip;
  std::vector<CaptionTarget> captions;
};

std::vector<T2lClip> WithCaptions(const stages::MotionStore& store,
                                  const std::vector<DualClip>& clips,
                                  const T2lTextBackend& backend) {
  std::vector<T2lClip> out;
  for (const DualClip& c : clips) {
    T2lClip t{c, {}};
    for (const auto& cap : store.motions[c.motion].captions) {
      CaptionTarget target;
      target.latents = c.latents;
      if (!(cap.start == 0 && cap.end == 0)) {
        const int64_t a = static_cast<int64_t>(cap.start * kFps);
        const int64_t b =
            std::min<int64_t>(static_cast<int64_t>(cap.end * kFps), c.frames);
        if (b - a < 40 || b - a >= 200) continue;
        target.latent0 =
            std::min<int64_t>(c.latents - 1, std::llround(a / kFps));
        target.latents = std::min<int64_t>(stages::NumLatents(b - a),
                                           c.latents - target.latent0);
      }
      target.codes = backend.Encode(backend.Words(cap));
      t.captions.push_back(std::move(target));
    }
    if (!t.captions.empty()) out.push_back(std::move(t));
  }
  return out;
}

struct Batch {
  T2lText text;
  torch::Tensor latents, valid;
};

// A padded batch; training picks each clip's caption from *rng, validation
// (rng == nullptr) takes the first.
Batch MakeBatch(const LatentTable& table,
                const std::vector<T2lClip>& clips,
                const std::vector<int64_t>& idx,
                const T2lTextBackend& backend,
                std::mt19937_64* rng,
                torch::Device device) {
  const int64_t b = static_cast<int64_t>(idx.size()), c = table.dim();
  std::vector<const CaptionTarget*> picked;
  int64_t j_max = 0;
  for (int64_t i : idx) {
    const auto& caps = clips[i].captions;
    const size_t k =
        rng ? static_cast<size_t>(std::uniform_int_distribution<int64_t>(
                  0, static_cast<int64_t>(caps.size()) - 1)(*rng))
            : 0;
    picked.push_back(&caps[k]);
    j_max = std::max(j_max, caps[k].latents);
  }
  torch::Tensor latents = torch::zeros({b, j_max, c});
  torch::Tensor valid = torch::zeros({b, j_max}, torch::kBool);
  float* l = latents.data_ptr<float>();
  bool* v = valid.data_ptr<bool>();
  std::vector<const std::vector<int64_t>*> codes;
  for (int64_t s = 0; s < b; ++s) {
    const CaptionTarget& t = *picked[s];
    const float* src =
        table.norm.data() + (clips[idx[s]].clip.latent_begin + t.latent0) * c;
    std::copy(src, src + t.latents * c, l + s * j_max * c);
    std::fill(v + s * j_max, v + s * j_max + t.latents, true);
    codes.push_back(&t.codes);
  }
  Batch out;
  out.text = backend.Batch(codes, device);
  out.latents = latents.to(device);
  out.valid = valid.to(device);
  return out;
}

// The stage's inputs: the latent table, the text backend and the captioned
// training and validation clips.
struct T2lData {
  LatentTable table;
  std::vector<T2lClip> train, val;
};

T2lData LoadT2lData(const RunContext& ctx, const T2lTextBackend& backend) {
  const stages::MotionStore store =
      stages::ReadMotionStore((ctx.InputDir("ingest") / "motions.h5").string());
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  T2lData d{ReadLatentTable(latents_path), {}, {}};
  for (const auto& [split, out] : {std::pair{stages::Split::kTrain, &d.train},
                                   std::pair{stages::Split::kVal, &d.val}})
    *out = WithCaptions(
        store, SelectClips(store, d.table, split, latents_path), backend);
  if (d.train.empty())
    throw InputError(ctx.config_path,
                     "t2l",
                     "no captioned training clips with 40 <= N < 200 frames");
  if (d.val.empty())
    LOG(WARNING) << "t2l: no validation clips; the last epoch is kept";
  return d;
}

// The mean masked smooth-L1 of the predicted latents over the validation
// clips (weighted by valid latents); NaN without validation clips.
double ValidationLoss(T2lModel& model,
                      const T2lData& d,
                      const T2lTextBackend& backend,
                      int64_t batch_size,
                      const torch::Device& device) {
  if (d.val.empty()) return std::nan("");
  double sum = 0, count = 0;
  const auto bs = static_cast<size_t>(batch_size);
  for (size_t s = 0; s < d.val.size(); s += bs) {
    std::vector<int64_t> idx;
    for (size_t i = s; i < std::min(d.val.size(), s + bs); ++i)
      idx.push_back(static_cast<int64_t>(i));
    const Batch b = MakeBatch(d.table, d.val, idx, backend, nullptr, device);
    const double w = b.valid.sum().item<double>();
    sum +=
        w * MaskedSmoothL1(model->Predict(b.text, b.valid), b.latents, b.valid)
                .item<double>();
    count += w;
  }
  return sum / count;
}

// Trains `model` with the one training loop (stages/nn/train_loop.h).
TrainLoopResult TrainT2l(const RunContext& ctx,
                         const stages::T2lOptions& options,
                         const T2lData& d,
                         const T2lTextBackend& backend,
                         T2lModel& model,
                         const torch::Device& device) {
  TrainLoopSpec spec;
  spec.name = "t2l";
  spec.model = model.ptr();
  spec.num_samples = static_cast<int64_t>(d.train.size());
  spec.batch_size = options.batch_size;
  spec.epochs = options.epochs;
  spec.steps = options.steps;
  spec.seed = ctx.seed;
  spec.lr = options.lr;
  spec.weight_decay = options.weight_decay;
  spec.train_loss = [&](const std::vector<int64_t>& idx, std::mt19937_64* rng) {
    const Batch b = MakeBatch(d.table, d.train, idx, backend, rng, device);
    return model->Loss(b.text, b.latents, b.valid).total;
  };
  spec.val_loss = [&]() {
    return ValidationLoss(model, d, backend, options.batch_size, device);
  };
  return RunTrainLoop(spec, ctx.checkpoints);
}

// Writes model.pt, model.json and train.json; returns the stage's report.
StageReport WriteT2l(const RunContext& ctx,
                     const stages::T2lOptions& options,
                     const T2lData& d,
                     T2lModel& model,
                     int64_t parameters,
                     const TrainLoopResult& r) {
  model->to(torch::kCPU);
  const std::string out = (ctx.stage_dir / "model.pt").string();
  const std::string tmp = TempPathFor(out);
  torch::save(model, tmp);
  CommitFile(tmp, out);
  WriteJson((ctx.stage_dir / "model.json").string(), T2lModelJson(model));
  Json train = TrainHistoryJson(r,
                                parameters,
                                static_cast<int64_t>(d.train.size()),
                                static_cast<int64_t>(d.val.size()));
  train["latent_dim"] = d.table.dim();
  train["text_features"] = options.text_features;
  train["val_loss_kind"] = "SL1(D(E_txt(text)), l) masked";
  WriteJson((ctx.stage_dir / "train.json").string(), train);
  return TrainedStageReport(r,
                            parameters,
                            static_cast<int64_t>(d.train.size()),
                            {"model.pt", "model.json", "train.json"});
}

}  // namespace

StageReport RunT2lStage(const RunContext& ctx) {
  const stages::T2lOptions options =
      stages::ReadT2lOptions(ctx.config->Section("t2l"));
  const torch::Device device = ParseDevice(ctx.config_path, ctx.device);
  const T2lTextBackend backend(options);
  const T2lData d = LoadT2lData(ctx, backend);

  torch::manual_seed(ctx.seed);
  T2lModel model(options, d.table.dim());
  model->to(device);
  const int64_t parameters = CountParameters(*model);
  LOG(INFO) << "t2l: " << parameters << " parameters, " << d.train.size()
            << " training clips, " << d.val.size() << " validation clips";
  const TrainLoopResult r = TrainT2l(ctx, options, d, backend, model, device);
  return WriteT2l(ctx, options, d, model, parameters, r);
}

}  // namespace comand::torch_stages

COMAND_STAGE_RUN(t2l, ::comand::torch_stages::RunT2lStage)
