#include "eval/torch/evaluator_train.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>
#include <torch/nn/utils/clip_grad.h>
#include <torch/optim/adam.h>
#include <torch/serialize.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/text/pos.h"
#include "stages/nn/train_loop.h"

namespace comand::eval_torch {
namespace {

constexpr uint64_t kValidationSeedSalt = 0x5eed'e7a1'0000'0001ULL;
constexpr uint64_t kStepSeedMix = 0x9E37'79B9'7F4A'7C15ULL;
constexpr int64_t kCheckpointSteps = 50;

uint64_t UniformBelow(std::mt19937_64* rng, uint64_t bound) {
  const uint64_t threshold = (0 - bound) % bound;
  while (true) {
    const uint64_t r = (*rng)();
    if (r >= threshold) return r % bound;
  }
}

// A shift in {0, ..., rows - 2} (numpy randint(0, rows - 1)).
int64_t DrawShift(std::mt19937_64* rng, int64_t rows) {
  if (rows < 2) return 0;
  return static_cast<int64_t>(
      UniformBelow(rng, static_cast<uint64_t>(rows - 1)));
}

// The two Adam optimisers of §4 (text encoder; motion encoder with the
// movement encoder), each network's gradient norm clipped to clip_norm
// before its step. Checkpointed as torch::optim archives "text_opt" and
// "motion_opt".
class EvaluatorOptimizer : public torch_stages::TrainOptimizer {
 public:
  EvaluatorOptimizer(Evaluator model, const EvaluatorOptions& options)
      : clip_norm_(options.clip_norm),
        text_params_(model->text_encoder->parameters()),
        motion_params_(model->motion_encoder->parameters()) {
    for (const auto& p : model->movement_encoder->parameters())
      motion_params_.push_back(p);
    text_opt_ = std::make_unique<torch::optim::Adam>(
        text_params_, torch::optim::AdamOptions(options.lr));
    motion_opt_ = std::make_unique<torch::optim::Adam>(
        motion_params_, torch::optim::AdamOptions(options.lr));
  }
  void ZeroGrad() override {
    text_opt_->zero_grad();
    motion_opt_->zero_grad();
  }
  void Step(int64_t /*step*/) override {
    torch::nn::utils::clip_grad_norm_(text_params_, clip_norm_);
    torch::nn::utils::clip_grad_norm_(motion_params_, clip_norm_);
    text_opt_->step();
    motion_opt_->step();
  }
  void Save(torch::serialize::OutputArchive* archive) const override {
    torch::serialize::OutputArchive text_opt, motion_opt;
    text_opt_->save(text_opt);
    motion_opt_->save(motion_opt);
    archive->write("text_opt", text_opt);
    archive->write("motion_opt", motion_opt);
  }
  void Load(torch::serialize::InputArchive* archive) override {
    torch::serialize::InputArchive text_opt, motion_opt;
    archive->read("text_opt", text_opt);
    archive->read("motion_opt", motion_opt);
    text_opt_->load(text_opt);
    motion_opt_->load(motion_opt);
  }

 private:
  double clip_norm_;
  std::vector<torch::Tensor> text_params_, motion_params_;
  std::unique_ptr<torch::optim::Adam> text_opt_, motion_opt_;
};

// The seeds of step k (see the header's determinism note).
torch_stages::StepSeeds EvaluatorStepSeeds(uint64_t seed, int64_t step) {
  torch_stages::StepSeeds seeds;
  seeds.rng = seed + kStepSeedMix * static_cast<uint64_t>(step + 1);
  seeds.torch = seeds.rng + 1;
  return seeds;
}

}  // namespace

TextInput MakeTextInput(const std::vector<text::Token>& tokens,
                        const WordTable& table,
                        int64_t max_text_len) {
  const int64_t other = static_cast<int64_t>(text::PosClass::kOther);
  TextInput t;
  t.words.push_back(table.Index("sos"));
  t.pos.push_back(other);
  const int64_t n = std::min<int64_t>(max_text_len, tokens.size());
  for (int64_t i = 0; i < n; ++i) {
    const int64_t row = table.Find(tokens[i].word);
    if (row < 0) {
      t.words.push_back(table.Index("unk"));
      t.pos.push_back(other);
    } else {
      t.words.push_back(row);
      t.pos.push_back(text::PosIndex(tokens[i]));
    }
  }
  t.words.push_back(table.Index("eos"));
  t.pos.push_back(other);
  t.length = static_cast<int64_t>(t.words.size());
  while (static_cast<int64_t>(t.words.size()) < max_text_len + 2) {
    t.words.push_back(table.Index("unk"));
    t.pos.push_back(other);
  }
  return t;
}

EvaluatorBatch MakeEvaluatorBatch(const std::vector<EvaluatorClip>& clips,
                                  const std::vector<int64_t>& indices,
                                  const WordTable& table,
                                  std::mt19937_64* rng,
                                  torch::Device device) {
  const int64_t b = static_cast<int64_t>(indices.size());
  CHECK_GT(b, 0);
  const int64_t dim_pose = clips[indices[0]].motion.cols();
  const int64_t text_len = kMaxTextLen + 2;
  const int64_t dw = table.Dim();
  std::vector<float> motions(b * kMaxMotionLength * dim_pose, 0.0f);
  std::vector<float> words(b * text_len * dw, 0.0f);
  std::vector<float> pos(b * text_len * kNumPos, 0.0f);
  std::vector<int64_t> m_lens(b), cap_lens(b);
  for (int64_t i = 0; i < b; ++i) {
    const EvaluatorClip& clip = clips[indices[i]];
    CHECK(!clip.texts.empty());
    CHECK_EQ(clip.motion.cols(), dim_pose);
    // Caption first, then the coin, then the start (T2M's order).
    const TextInput& t = clip.texts[UniformBelow(rng, clip.texts.size())];
    const int64_t length = clip.motion.rows();
    const bool twice =
        UniformBelow(rng, 3) == 2;  // ['single','single','double']
    int64_t crop = (length / kUnitLength - (twice ? 1 : 0)) * kUnitLength;
    crop = std::min(crop, kMaxMotionLength);
    CHECK_GE(crop, kUnitLength) << "clip of " << length << " frames";
    const int64_t start =
        static_cast<int64_t>(UniformBelow(rng, length - crop + 1));
    for (int64_t f = 0; f < crop; ++f) {
      std::copy_n(clip.motion.row(start + f).data(),
                  dim_pose,
                  &motions[(i * kMaxMotionLength + f) * dim_pose]);
    }
    m_lens[i] = crop;
    for (int64_t p = 0; p < text_len; ++p) {
      std::copy_n(
          table.Vector(t.words[p]), dw, &words[(i * text_len + p) * dw]);
      pos[(i * text_len + p) * kNumPos + t.pos[p]] = 1.0f;
    }
    cap_lens[i] = t.length;
  }
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  EvaluatorBatch batch;
  batch.motions =
      torch::from_blob(motions.data(), {b, kMaxMotionLength, dim_pose}, f32)
          .to(device, false, true);
  batch.words = torch::from_blob(words.data(), {b, text_len, dw}, f32)
                    .to(device, false, true);
  batch.pos = torch::from_blob(pos.data(), {b, text_len, kNumPos}, f32)
                  .to(device, false, true);
  batch.m_lens = torch::tensor(m_lens, torch::kInt64);
  batch.cap_lens = torch::tensor(cap_lens, torch::kInt64);
  return batch;
}

void MakeTextTensors(const std::vector<TextInput>& texts,
                     const WordTable& table,
                     torch::Device device,
                     torch::Tensor* words,
                     torch::Tensor* pos,
                     torch::Tensor* cap_lens) {
  const int64_t b = static_cast<int64_t>(texts.size());
  const int64_t l = kMaxTextLen + 2, dw = table.Dim();
  std::vector<float> w(b * l * dw, 0.0f), p(b * l * kNumPos, 0.0f);
  std::vector<int64_t> c(b);
  for (int64_t i = 0; i < b; ++i) {
    const TextInput& t = texts[i];
    CHECK_EQ(static_cast<int64_t>(t.words.size()), l);
    for (int64_t j = 0; j < l; ++j) {
      std::copy_n(table.Vector(t.words[j]), dw, &w[(i * l + j) * dw]);
      p[(i * l + j) * kNumPos + t.pos[j]] = 1.0f;
    }
    c[i] = t.length;
  }
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  *words = torch::from_blob(w.data(), {b, l, dw}, f32).to(device, false, true);
  *pos =
      torch::from_blob(p.data(), {b, l, kNumPos}, f32).to(device, false, true);
  *cap_lens = torch::tensor(c, torch::kInt64);
}

void MakeMotionTensors(const std::vector<const RowMatrixXf*>& motions,
                       torch::Device device,
                       torch::Tensor* padded,
                       torch::Tensor* m_lens) {
  const int64_t b = static_cast<int64_t>(motions.size());
  CHECK_GT(b, 0);
  const int64_t d = motions[0]->cols();
  std::vector<float> x(b * kMaxMotionLength * d, 0.0f);
  std::vector<int64_t> lens(b);
  for (int64_t i = 0; i < b; ++i) {
    const RowMatrixXf& m = *motions[i];
    CHECK_EQ(m.cols(), d);
    CHECK(m.rows() >= kUnitLength && m.rows() <= kMaxMotionLength)
        << "motion of " << m.rows() << " frames";
    std::copy_n(m.data(), m.size(), &x[i * kMaxMotionLength * d]);
    lens[i] = m.rows();
  }
  *padded = torch::from_blob(x.data(),
                             {b, kMaxMotionLength, d},
                             torch::TensorOptions().dtype(torch::kFloat32))
                .to(device, false, true);
  *m_lens = torch::tensor(lens, torch::kInt64);
}

torch::Tensor ContrastiveLoss(const torch::Tensor& text,
                              const torch::Tensor& motion,
                              double margin,
                              int64_t shift) {
  const int64_t b = text.size(0);
  const torch::Tensor d_pos = torch::pairwise_distance(text, motion, 2, 1e-6);
  const torch::Tensor idx =
      (torch::arange(shift, b + shift, torch::kInt64) % b).to(motion.device());
  const torch::Tensor d_neg =
      torch::pairwise_distance(text, motion.index_select(0, idx), 2, 1e-6);
  return d_pos.pow(2).mean() + torch::clamp(margin - d_neg, 0.0).pow(2).mean();
}

std::array<double, 3> RPrecision(const torch::Tensor& text,
                                 const torch::Tensor& motion,
                                 int64_t pool) {
  CHECK_GE(pool, 2);
  std::array<double, 3> hits{0, 0, 0};
  const int64_t blocks = text.size(0) / pool;
  if (blocks == 0) return hits;
  const torch::Tensor t = text.to(torch::kCPU, torch::kFloat32);
  const torch::Tensor m = motion.to(torch::kCPU, torch::kFloat32);
  for (int64_t k = 0; k < blocks; ++k) {
    const torch::Tensor tb = t.narrow(0, k * pool, pool);
    const torch::Tensor mb = m.narrow(0, k * pool, pool);
    const torch::Tensor d = torch::cdist(tb, mb);  // [pool, pool]
    const torch::Tensor diag = d.diagonal().unsqueeze(1);
    // Rank of the own motion: how many motions are strictly closer.
    const torch::Tensor rank = (d < diag).sum(1);
    for (int j = 0; j < 3; ++j) hits[j] += (rank <= j).sum().item<double>();
  }
  for (double& h : hits) h /= static_cast<double>(blocks * pool);
  return hits;
}

ValidationResult Validate(Evaluator model,
                          const std::vector<EvaluatorClip>& clips,
                          const WordTable& table,
                          const EvaluatorOptions& options,
                          uint64_t seed,
                          torch::Device device) {
  ValidationResult r;
  const int64_t n = static_cast<int64_t>(clips.size());
  r.items = n;
  if (n < 2) {
    r.loss = std::nan("");
    return r;
  }
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  const std::vector<int64_t> order =
      torch_stages::EpochPermutation(n, seed ^ kValidationSeedSalt, 0);
  std::mt19937_64 rng(seed ^ kValidationSeedSalt);
  const int64_t rows = std::min(options.batch_size, n);
  std::vector<torch::Tensor> texts, motions;
  double loss = 0;
  int64_t batches = 0;
  for (int64_t b = 0; b + rows <= n; b += rows) {
    const std::vector<int64_t> idx(order.begin() + b, order.begin() + b + rows);
    const EvaluatorBatch batch =
        MakeEvaluatorBatch(clips, idx, table, &rng, device);
    const torch::Tensor t =
        model->EncodeText(batch.words, batch.pos, batch.cap_lens);
    const torch::Tensor m = model->EncodeMotion(batch.motions, batch.m_lens);
    // The expectation of the training loss over the shift draw, exactly:
    // the mean over every shift in {0, ..., rows - 2}. The official code
    // draws one shift per batch, which on a small validation set makes the
    // selection noisy; on a large one both agree.
    double expected = 0;
    for (int64_t shift = 0; shift < rows - 1; ++shift)
      expected += ContrastiveLoss(t, m, options.margin, shift).item<double>();
    loss += expected / static_cast<double>(rows - 1);
    ++batches;
    texts.push_back(t.cpu());
    motions.push_back(m.cpu());
  }
  r.loss = loss / static_cast<double>(batches);
  r.pool = std::min<int64_t>(32, n);
  r.r_precision = RPrecision(torch::cat(texts), torch::cat(motions), r.pool);
  if (was_training) model->train();
  return r;
}

// ---------------------------------------------------------------- loop

TrainResult TrainEvaluator(Evaluator model,
                           const EvaluatorOptions& options,
                           const std::vector<EvaluatorClip>& train,
                           const std::vector<EvaluatorClip>& val,
                           const WordTable& table,
                           uint64_t seed,
                           torch::Device device,
                           CheckpointStore* checkpoints) {
  if (train.size() < 2)
    throw InputError("evaluator", "train", "needs at least 2 training clips");
  model->to(device);
  torch_stages::TrainLoopSpec spec;
  spec.name = "evaluator";
  spec.model = model.ptr();
  spec.num_samples = static_cast<int64_t>(train.size());
  spec.batch_size = std::min(options.batch_size, spec.num_samples);
  spec.drop_last = true;
  spec.epochs = options.epochs;
  spec.steps = options.steps;
  spec.seed = seed;
  spec.optimizer = std::make_shared<EvaluatorOptimizer>(model, options);
  spec.step_seeds = [seed](int64_t step) {
    return EvaluatorStepSeeds(seed, step);
  };
  spec.checkpoint_min_steps = kCheckpointSteps;
  const int64_t rows = spec.batch_size;
  spec.train_loss = [&, rows](const std::vector<int64_t>& idx,
                              std::mt19937_64* rng) {
    const EvaluatorBatch batch =
        MakeEvaluatorBatch(train, idx, table, rng, device);
    const int64_t shift = DrawShift(rng, rows);
    const torch::Tensor t =
        model->EncodeText(batch.words, batch.pos, batch.cap_lens);
    const torch::Tensor m = model->EncodeMotion(batch.motions, batch.m_lens);
    return ContrastiveLoss(t, m, options.margin, shift);
  };
  ValidationResult last;
  spec.val_loss = [&] {
    last = Validate(model, val, table, options, seed, device);
    return last.loss;
  };
  spec.epoch_note = [&last](int64_t /*steps_done*/) {
    return ", val R@3 " + std::to_string(last.r_precision[2]);
  };
  const torch_stages::TrainLoopResult r =
      torch_stages::RunTrainLoop(spec, checkpoints);
  TrainResult result;
  result.epochs = r.epochs;
  result.kept_epoch = r.kept_epoch;
  result.steps = r.total_steps;
  result.resumed_from_step = r.resumed_from_step;
  result.seconds = r.seconds;
  model->eval();
  result.validation = Validate(model, val, table, options, seed, device);
  return result;
}

}  // namespace comand::eval_torch
