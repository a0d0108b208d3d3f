#include "eval/torch/evaluator_train.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glog/logging.h>
#include <torch/nn/utils/clip_grad.h>
#include <torch/serialize.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/text/pos.h"
#include "stages/pae/torch/pae_train.h"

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

int64_t ReadInt(torch::serialize::InputArchive& archive,
                const std::string& key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toInt();
}

std::vector<torch::Tensor> CloneParameters(Evaluator model) {
  std::vector<torch::Tensor> out;
  for (const auto& p : model->parameters()) out.push_back(p.detach().clone());
  return out;
}

void RestoreParameters(Evaluator model, const std::vector<torch::Tensor>& v) {
  torch::NoGradGuard no_grad;
  auto params = model->parameters();
  CHECK_EQ(params.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) params[i].copy_(v[i]);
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

// ---------------------------------------------------------------- trainer

EvaluatorTrainer::EvaluatorTrainer(Evaluator model,
                                   const EvaluatorOptions& options,
                                   int64_t num_clips,
                                   uint64_t seed)
    : model_(std::move(model)),
      options_(options),
      num_clips_(num_clips),
      seed_(seed) {
  CHECK_GE(num_clips, 2);
  batch_rows_ = std::min(options.batch_size, num_clips);
  steps_per_epoch_ = num_clips / batch_rows_;
  total_steps_ =
      options.steps > 0 ? options.steps : options.epochs * steps_per_epoch_;
  text_params_ = model_->text_encoder->parameters();
  motion_params_ = model_->motion_encoder->parameters();
  for (const auto& p : model_->movement_encoder->parameters())
    motion_params_.push_back(p);
  text_opt_ = std::make_unique<torch::optim::Adam>(
      text_params_, torch::optim::AdamOptions(options.lr));
  motion_opt_ = std::make_unique<torch::optim::Adam>(
      motion_params_, torch::optim::AdamOptions(options.lr));
}

std::vector<int64_t> EvaluatorTrainer::BatchIndices() {
  const int64_t epoch = step_ / steps_per_epoch_;
  if (epoch != permutation_epoch_) {
    permutation_ = torch_stages::EpochPermutation(num_clips_, seed_, epoch);
    permutation_epoch_ = epoch;
  }
  const int64_t begin = (step_ % steps_per_epoch_) * batch_rows_;
  return std::vector<int64_t>(permutation_.begin() + begin,
                              permutation_.begin() + begin + batch_rows_);
}

std::mt19937_64 EvaluatorTrainer::StepRng() const {
  return std::mt19937_64(seed_ +
                         kStepSeedMix * static_cast<uint64_t>(step_ + 1));
}

double EvaluatorTrainer::TrainStep(const EvaluatorBatch& batch, int64_t shift) {
  model_->train();
  // The movement encoder's dropout draws from libtorch's generator: seed it
  // per step so that a resumed run repeats the uninterrupted one.
  torch::manual_seed(seed_ + kStepSeedMix * static_cast<uint64_t>(step_ + 1) +
                     1);
  text_opt_->zero_grad();
  motion_opt_->zero_grad();
  const torch::Tensor t =
      model_->EncodeText(batch.words, batch.pos, batch.cap_lens);
  const torch::Tensor m = model_->EncodeMotion(batch.motions, batch.m_lens);
  torch::Tensor loss = ContrastiveLoss(t, m, options_.margin, shift);
  loss.backward();
  torch::nn::utils::clip_grad_norm_(text_params_, options_.clip_norm);
  torch::nn::utils::clip_grad_norm_(motion_params_, options_.clip_norm);
  text_opt_->step();
  motion_opt_->step();
  ++step_;
  return loss.item<double>();
}

void EvaluatorTrainer::Save(const std::string& path) const {
  torch::serialize::OutputArchive archive, model, text_opt, motion_opt;
  model_->save(model);
  text_opt_->save(text_opt);
  motion_opt_->save(motion_opt);
  archive.write("model", model);
  archive.write("text_opt", text_opt);
  archive.write("motion_opt", motion_opt);
  archive.write("step", c10::IValue(step_));
  archive.write("seed", c10::IValue(static_cast<int64_t>(seed_)));
  archive.write("num_clips", c10::IValue(num_clips_));
  archive.save_to(path);
}

void EvaluatorTrainer::Load(const std::string& path) {
  torch::serialize::InputArchive archive, model, text_opt, motion_opt;
  archive.load_from(path);
  if (ReadInt(archive, "seed") != static_cast<int64_t>(seed_) ||
      ReadInt(archive, "num_clips") != num_clips_) {
    throw InputError(path, "", "checkpoint of another seed or data set");
  }
  archive.read("model", model);
  archive.read("text_opt", text_opt);
  archive.read("motion_opt", motion_opt);
  model_->load(model);
  text_opt_->load(text_opt);
  motion_opt_->load(motion_opt);
  step_ = ReadInt(archive, "step");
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
  EvaluatorTrainer trainer(model, options, train.size(), seed);
  TrainResult result;
  double best_val = INFINITY;
  std::vector<torch::Tensor> best;
  if (checkpoints != nullptr) {
    if (const auto last = checkpoints->LatestStep()) {
      const std::string path = checkpoints->PathFor(*last).string();
      trainer.Load(path);
      const Json h = ReadJson(path + ".json");
      result.epochs = h.at("epochs");
      result.kept_epoch = h.at("kept_epoch").get<int64_t>();
      best_val = h.at("best_val").get<double>();
      torch::load(model, (checkpoints->dir() / "best.pt").string());
      best = CloneParameters(model);
      trainer.Load(path);  // the current parameters again
      LOG(INFO) << "evaluator: resumed from step " << trainer.StepIndex();
    }
  }
  result.resumed_from_step = trainer.StepIndex();
  int64_t last_checkpoint = trainer.StepIndex();
  const auto start = std::chrono::steady_clock::now();
  Progress progress("evaluator", trainer.TotalSteps());
  progress.Update(trainer.StepIndex());
  double epoch_loss = 0;
  int64_t epoch_steps = 0;
  while (!trainer.Done()) {
    std::mt19937_64 rng = trainer.StepRng();
    const std::vector<int64_t> idx = trainer.BatchIndices();
    const EvaluatorBatch batch =
        MakeEvaluatorBatch(train, idx, table, &rng, device);
    epoch_loss +=
        trainer.TrainStep(batch, DrawShift(&rng, trainer.BatchRows()));
    ++epoch_steps;
    progress.Update(trainer.StepIndex());
    const bool epoch_end =
        trainer.StepIndex() % trainer.StepsPerEpoch() == 0 || trainer.Done();
    if (!epoch_end) continue;
    const int64_t epoch = (trainer.StepIndex() - 1) / trainer.StepsPerEpoch();
    const ValidationResult v =
        Validate(model, val, table, options, seed, device);
    const double train_loss = epoch_loss / static_cast<double>(epoch_steps);
    result.epochs.push_back(
        {{"epoch", epoch},
         {"steps", trainer.StepIndex()},
         {"train_loss", train_loss},
         {"val_loss", std::isnan(v.loss) ? Json(nullptr) : Json(v.loss)}});
    const double score =
        std::isnan(v.loss) ? -static_cast<double>(epoch) : v.loss;
    if (score < best_val) {
      best_val = score;
      result.kept_epoch = epoch;
      best = CloneParameters(model);
      if (checkpoints != nullptr) {
        const std::string p = (checkpoints->dir() / "best.pt").string();
        const std::string tmp = TempPathFor(p);
        torch::save(model, tmp);
        CommitFile(tmp, p);
      }
    }
    VLOG(1) << "evaluator epoch " << epoch << ": train loss " << train_loss
            << ", val loss " << v.loss << ", val R@3 " << v.r_precision[2];
    // Checkpoint at epoch ends, but at most every kCheckpointSteps steps
    // (small data sets have epochs of a few steps) and always at the end.
    const bool checkpoint_now =
        trainer.Done() ||
        trainer.StepIndex() - last_checkpoint >= kCheckpointSteps;
    if (checkpoints != nullptr && checkpoint_now) {
      const int64_t step = trainer.StepIndex();
      last_checkpoint = step;
      WriteJson(checkpoints->PathFor(step).string() + ".json",
                {{"epochs", result.epochs},
                 {"kept_epoch", result.kept_epoch},
                 {"best_val", best_val}});
      trainer.Save(checkpoints->TempPathFor(step).string());
      checkpoints->Commit(step);
    }
    epoch_loss = 0;
    epoch_steps = 0;
  }
  progress.Finish();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (!best.empty()) RestoreParameters(model, best);
  model->eval();
  result.validation = Validate(model, val, table, options, seed, device);
  result.steps = trainer.TotalSteps();
  return result;
}

}  // namespace comand::eval_torch
