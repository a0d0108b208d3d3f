#include "stages/evaluator/evaluator_stage.h"

#include <filesystem>
#include <set>

#include <glog/logging.h>

#include "eval/torch/evaluator_model.h"
#include "eval/torch/evaluator_train.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/text/captions.h"
#include "pipeline/core/text/word_vectors.h"
#include "pipeline/engine/stage.h"
#include "stages/evaluator/evaluator_options.h"
#include "stages/evaluator/torch/evaluator_stage.h"
#include "stages/ingest/motion_store.h"
#include "stages/nn/torch_runtime.h"

namespace comand::eval_torch {
namespace {
namespace fs = std::filesystem;

constexpr int64_t kMinClipFrames = 2 * kUnitLength;  // L' >= 4 for "double"

Json SizesJson(const EvaluatorSizes& s) {
  return {{"dim_pose", s.dim_pose},
          {"dim_word", s.dim_word},
          {"movement_hidden", s.movement_hidden},
          {"movement_latent", s.movement_latent},
          {"motion_hidden", s.motion_hidden},
          {"text_hidden", s.text_hidden},
          {"embedding_size", s.embedding_size}};
}

int64_t CountParameters(Evaluator model) {
  int64_t n = 0;
  for (const auto& p : model->parameters()) n += p.numel();
  return n;
}

// The vocabulary of the store's captions that the full table knows, with
// sos, eos and unk, as a small word table (sorted words).
WordTable StoreVocabulary(const stages::MotionStore& store,
                          const text::WordVectors& full,
                          const std::string& store_path) {
  std::set<std::string> words = {"sos", "eos", "unk"};
  for (const auto& m : store.motions) {
    for (const auto& c : m.captions) {
      for (const auto& t : text::ParseTokens(store_path, c.tokens)) {
        if (full.Contains(t.word)) words.insert(t.word);
      }
    }
  }
  std::vector<std::string> list(words.begin(), words.end());
  std::vector<float> vectors;
  vectors.reserve(list.size() * full.Dim());
  for (const auto& w : list) {
    const Eigen::VectorXf v = full.Lookup(w);
    vectors.insert(vectors.end(), v.data(), v.data() + v.size());
  }
  return WordTable(
      std::move(list), std::move(vectors), full.Dim(), full.path());
}

// The clips of one split (evaluation.md §2.3): a motion's whole-motion
// captions make one clip of the whole motion, each sub-caption its own clip
// of its frame range. Clips shorter than 8 frames are skipped and counted.
std::vector<EvaluatorClip> SplitClips(const stages::MotionStore& store,
                                      stages::Split split,
                                      const WordTable& table,
                                      const std::string& store_path,
                                      int64_t* skipped) {
  std::vector<EvaluatorClip> clips;
  const Eigen::RowVectorXf mean = store.mean.transpose();
  const Eigen::RowVectorXf inv_std = store.std.cwiseInverse().transpose();
  const auto normalise = [&](const RowMatrixXf& f, int begin, int end) {
    RowMatrixXf out = f.middleRows(begin, end - begin);
    out = (out.rowwise() - mean).array().rowwise() * inv_std.array();
    return out;
  };
  for (int idx : store.IndicesOf(split)) {
    const stages::MotionRecord& m = store.motions[idx];
    const int frames = static_cast<int>(m.features.rows());
    EvaluatorClip whole;
    for (const auto& c : m.captions) {
      text::Caption caption;
      caption.start = c.start;
      caption.end = c.end;
      const TextInput t =
          MakeTextInput(text::ParseTokens(store_path, c.tokens), table);
      if (text::CoversWholeMotion(caption)) {
        whole.texts.push_back(t);
        continue;
      }
      auto [begin, end] = text::FrameRange(caption);
      begin = std::max(0, begin);
      end = std::min(frames, end);
      if (end - begin < kMinClipFrames) {
        ++*skipped;
        continue;
      }
      EvaluatorClip sub;
      sub.motion = normalise(m.features, begin, end);
      sub.texts.push_back(t);
      clips.push_back(std::move(sub));
    }
    if (!whole.texts.empty()) {
      if (frames < kMinClipFrames) {
        ++*skipped;
        continue;
      }
      whole.motion = normalise(m.features, 0, frames);
      clips.push_back(std::move(whole));
    }
  }
  return clips;
}

StageReport LoadConverted(const RunContext& ctx, const EvaluatorOptions& o) {
  fs::path path = o.weights;
  WeightsExtras extras;
  Evaluator model = LoadEvaluatorWeights(path.string(), &extras);
  if (extras.words.empty()) {
    throw InputError(
        path.string(),
        "/words",
        "the evaluator stage needs a word table: convert the "
        "official weights with tools/convert_evaluator.py --vocab");
  }
  if (extras.mean.empty()) {
    const stages::MotionStore store = stages::ReadMotionStore(
        (ctx.InputDir("ingest") / "motions.h5").string());
    LOG(WARNING) << "evaluator: " << path.string()
                 << " has no /stats; using the dataset's Mean/Std";
    extras.mean.assign(store.mean.data(),
                       store.mean.data() + store.mean.size());
    extras.std.assign(store.std.data(), store.std.data() + store.std.size());
  }
  if (extras.source.empty()) extras.source = path.string();
  SaveEvaluatorWeights((ctx.stage_dir / "weights.h5").string(), model, extras);
  const Json train = {{"weights", path.string()},
                      {"trained", false},
                      {"sizes", SizesJson(model->sizes)},
                      {"parameters", CountParameters(model)},
                      {"epochs", Json::array()},
                      {"kept_epoch", nullptr}};
  WriteJson((ctx.stage_dir / "train.json").string(), train);
  StageReport report;
  report.outputs = {"weights.h5", "train.json"};
  report.summary = {{"trained", false},
                    {"parameters", CountParameters(model)},
                    {"sizes", SizesJson(model->sizes)}};
  return report;
}

// The network sizes of `o` for a store of `dim_pose` features and a word
// table of `dim_word`.
EvaluatorSizes SizesOf(const EvaluatorOptions& o,
                       int64_t dim_pose,
                       int64_t dim_word) {
  EvaluatorSizes sizes;
  sizes.dim_pose = dim_pose;
  sizes.movement_hidden = o.movement_hidden;
  sizes.movement_latent = o.movement_hidden;
  sizes.motion_hidden = o.motion_hidden;
  sizes.dim_word = dim_word;
  sizes.text_hidden = o.text_hidden;
  sizes.embedding_size = o.embedding_size;
  return sizes;
}

// What training reads: the store, its vocabulary and the clips.
struct EvaluatorData {
  stages::MotionStore store;
  text::WordVectors full;
  WordTable table;
  std::vector<EvaluatorClip> train, val;
  int64_t skipped = 0;
};

void LoadEvaluatorData(const RunContext& ctx, EvaluatorData* d) {
  const std::string store_path =
      (ctx.InputDir("ingest") / "motions.h5").string();
  d->store = stages::ReadMotionStore(store_path);
  d->table = StoreVocabulary(d->store, d->full, store_path);
  d->train = SplitClips(
      d->store, stages::Split::kTrain, d->table, store_path, &d->skipped);
  d->val = SplitClips(
      d->store, stages::Split::kVal, d->table, store_path, &d->skipped);
  if (d->train.size() < 2)
    throw InputError(store_path, "train", "fewer than 2 training clips");
  if (d->val.size() < 2)
    LOG(WARNING) << "evaluator: fewer than 2 validation clips; the last "
                    "epoch is kept and val_loss is null";
}

// Writes weights.h5 and train.json of a trained evaluator; returns the
// stage's report.
StageReport WriteTrained(const RunContext& ctx,
                         const EvaluatorData& d,
                         const Evaluator& model,
                         int64_t parameters,
                         const TrainResult& r) {
  WeightsExtras extras;
  extras.mean.assign(d.store.mean.data(),
                     d.store.mean.data() + d.store.mean.size());
  extras.std.assign(d.store.std.data(),
                    d.store.std.data() + d.store.std.size());
  extras.words = d.table;
  extras.source = "comand evaluator stage (trained, " + d.full.Source() + ")";
  SaveEvaluatorWeights((ctx.stage_dir / "weights.h5").string(), model, extras);
  const Json rp = {r.validation.r_precision[0],
                   r.validation.r_precision[1],
                   r.validation.r_precision[2]};
  const Json val_loss =
      std::isnan(r.validation.loss) ? Json(nullptr) : Json(r.validation.loss);
  const Json train_json = {{"trained", true},
                           {"epochs", r.epochs},
                           {"kept_epoch", r.kept_epoch},
                           {"val_loss", val_loss},
                           {"best_val_loss", val_loss},
                           {"val_r_precision", rp},
                           {"val_pool", r.validation.pool},
                           {"sizes", SizesJson(model->sizes)},
                           {"parameters", parameters},
                           {"train_clips", d.train.size()},
                           {"val_clips", d.val.size()},
                           {"skipped_clips", d.skipped},
                           {"words", d.table.Size()},
                           {"steps", r.steps}};
  WriteJson((ctx.stage_dir / "train.json").string(), train_json);

  StageReport report;
  report.outputs = {"weights.h5", "train.json"};
  report.num_items = r.steps;
  report.num_skipped = d.skipped;
  report.summary = {{"trained", true},
                    {"kept_epoch", r.kept_epoch},
                    {"val_loss", val_loss},
                    {"val_r_precision", rp},
                    {"val_pool", r.validation.pool},
                    {"parameters", parameters},
                    {"train_clips", d.train.size()}};
  const int64_t ran = r.steps - r.resumed_from_step;
  report.timing = {{"seconds_per_step", ran > 0 ? r.seconds / ran : 0.0},
                   {"resumed_from_step", r.resumed_from_step}};
  return report;
}

}  // namespace

StageReport RunEvaluatorStage(const RunContext& ctx) {
  const EvaluatorOptions o =
      ReadEvaluatorOptions(ctx.config->Section("evaluator"));
  if (!o.weights.empty()) return LoadConverted(ctx, o);
  const torch::Device device =
      torch_stages::ParseDevice(ctx.config_path, ctx.device);
  EvaluatorData d;
  LoadEvaluatorData(ctx, &d);
  torch::manual_seed(ctx.seed);
  Evaluator model(SizesOf(o, d.store.mean.size(), d.table.Dim()));
  const int64_t parameters = CountParameters(model);
  LOG(INFO) << "evaluator: " << parameters << " parameters, " << d.train.size()
            << " training clips, " << d.val.size() << " validation clips, "
            << d.table.Size() << " words";
  const TrainResult r = TrainEvaluator(
      model, o, d.train, d.val, d.table, ctx.seed, device, ctx.checkpoints);
  LOG(INFO) << "evaluator: kept epoch " << r.kept_epoch
            << ", validation R@1/2/3 " << r.validation.r_precision[0] << "/"
            << r.validation.r_precision[1] << "/" << r.validation.r_precision[2]
            << " (pool " << r.validation.pool << ")";
  return WriteTrained(ctx, d, model, parameters, r);
}

}  // namespace comand::eval_torch

COMAND_STAGE_RUN(evaluator, ::comand::eval_torch::RunEvaluatorStage)
