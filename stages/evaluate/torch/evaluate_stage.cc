#include "stages/evaluate/evaluate_stage.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include <glog/logging.h>
#include <torch/types.h>
#include <torch/utils.h>

#include "eval/metrics.h"
#include "eval/protocol.h"
#include "eval/torch/evaluator_model.h"
#include "eval/torch/evaluator_train.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/text/captions.h"
#include "pipeline/engine/stage.h"
#include "stages/evaluate/evaluate_options.h"
#include "stages/evaluate/table3.h"
#include "stages/evaluate/test_items.h"
#include "stages/evaluate/torch/evaluate_stage.h"
#include "stages/evaluate/torch/multiaction_eval.h"
#include "stages/evaluator/evaluator_options.h"
#include "stages/generate/generation_cache.h"
#include "stages/ingest/motion_store.h"
#include "stages/nn/torch_runtime.h"

namespace comand::eval_torch {
namespace {

using evaluate::ItemDraw;
using evaluate::TestItem;

// What the evaluator needs of the data: normalised motions and captions.
struct EvalData {
  const stages::MotionStore* store = nullptr;
  std::vector<TestItem> items;
  // texts[i][c]: caption c of item i's motion, as the text encoder reads it.
  std::vector<std::vector<TextInput>> texts;
  Eigen::RowVectorXf mean, inv_std;  // evaluator normalisation [263]
};

// One crop of a motion, by reference.
struct MotionCrop {
  const RowMatrixXf* features;  // raw 263-d rows
  int first_row;
  int length;  // L'
};

class Embedder {
 public:
  Embedder(Evaluator model,
           const WordTable& words,
           const EvalData& data,
           int64_t batch_size,
           torch::Device device)
      : model_(std::move(model)),
        words_(words),
        data_(data),
        batch_size_(batch_size),
        device_(device) {}

  // [N, E] motion embeddings of the crops, rows in input order.
  RowMatrixXf Motions(const std::vector<MotionCrop>& crops) {
    RowMatrixXf out;
    for (size_t b0 = 0; b0 < crops.size(); b0 += batch_size_) {
      const size_t b = std::min<size_t>(batch_size_, crops.size() - b0);
      std::vector<RowMatrixXf> normalised(b);
      std::vector<const RowMatrixXf*> pointers(b);
      for (size_t i = 0; i < b; ++i) {
        const MotionCrop& c = crops[b0 + i];
        normalised[i] =
            (c.features->middleRows(c.first_row, c.length).rowwise() -
             data_.mean)
                .array()
                .rowwise() *
            data_.inv_std.array();
        pointers[i] = &normalised[i];
      }
      torch::Tensor padded, lens;
      MakeMotionTensors(pointers, device_, &padded, &lens);
      torch::NoGradGuard no_grad;
      Append(model_->EncodeMotion(padded, lens), &out);
    }
    return out;
  }

  // [N, E] text embeddings.
  RowMatrixXf Texts(const std::vector<TextInput>& texts) {
    RowMatrixXf out;
    for (size_t b0 = 0; b0 < texts.size(); b0 += batch_size_) {
      const size_t b = std::min<size_t>(batch_size_, texts.size() - b0);
      const std::vector<TextInput> batch(texts.begin() + b0,
                                         texts.begin() + b0 + b);
      torch::Tensor words, pos, lens;
      MakeTextTensors(batch, words_, device_, &words, &pos, &lens);
      torch::NoGradGuard no_grad;
      Append(model_->EncodeText(words, pos, lens), &out);
    }
    return out;
  }

 private:
  static void Append(const torch::Tensor& emb, RowMatrixXf* out) {
    const torch::Tensor c = emb.to(torch::kCPU).contiguous();
    const int64_t n = c.size(0), e = c.size(1);
    const int64_t old = out->rows();
    out->conservativeResize(old + n, e);
    std::copy_n(c.data_ptr<float>(), n * e, out->data() + old * e);
  }

  Evaluator model_;
  const WordTable& words_;
  const EvalData& data_;
  int64_t batch_size_;
  torch::Device device_;
};

// The ground-truth crops of a pass's draws.
std::vector<MotionCrop> RealCrops(const EvalData& data,
                                  const std::vector<ItemDraw>& draws) {
  std::vector<MotionCrop> crops;
  crops.reserve(draws.size());
  for (const ItemDraw& d : draws) {
    const TestItem& it = data.items[d.item];
    crops.push_back({&data.store->motions[it.motion].features,
                     it.first_row + d.start,
                     d.length});
  }
  return crops;
}

// Per-replication values of one row.
struct RowValues {
  std::vector<std::vector<double>> r_precision;
  std::vector<double> fid, diversity, matching;

  Json Summary() const {
    Json j;
    const auto rp = eval::MeanAndIntervalEach(r_precision);
    j["r_precision"] = {rp[0].mean, rp[1].mean, rp[2].mean};
    j["r_precision_ci"] = {rp[0].ci, rp[1].ci, rp[2].ci};
    const auto put = [&j](const char* key, const std::vector<double>& v) {
      const eval::MeanInterval m = eval::MeanAndInterval(v);
      j[key] = m.mean;
      j[std::string(key) + "_ci"] = m.ci;
    };
    put("fid", fid);
    put("diversity", diversity);
    put("matching_score", matching);
    j["per_replication"] = {{"r_precision", r_precision},
                            {"fid", fid},
                            {"diversity", diversity},
                            {"matching_score", matching}};
    return j;
  }
};

// Scores one row of one replication: R-precision and matching against the
// pass-A texts, FID against the pass-B statistics, Diversity of `motion`.
void ScoreRow(const RowMatrixXf& text,
              const RowMatrixXf& motion,
              const eval::Gaussian& gt,
              const eval::ProtocolSettings& protocol,
              uint32_t diversity_seed,
              int threads,
              RowValues* row) {
  const eval::MatchingResult m = eval::RPrecisionAndMatching<float>(
      text, motion, static_cast<int>(protocol.pool), threads);
  const double fid = eval::FrechetDistance(
      gt, eval::FitGaussian<float>(motion, threads), nullptr, threads);
  eval::LegacyRandomState rng(diversity_seed);
  row->r_precision.push_back(
      {m.r_precision[0], m.r_precision[1], m.r_precision[2]});
  row->matching.push_back(m.matching_score);
  row->fid.push_back(fid);
  row->diversity.push_back(
      eval::Diversity<float>(motion, protocol.diversity_times, &rng));
}

// The generated motion of each pass-A draw: the cached features of
// (caption, L') of the variant.
std::vector<MotionCrop> GeneratedCrops(const EvalData& data,
                                       const std::vector<ItemDraw>& draws,
                                       const generate::CacheVariant& variant,
                                       const std::string& source,
                                       const std::string& name) {
  std::vector<MotionCrop> crops;
  crops.reserve(draws.size());
  for (const ItemDraw& d : draws) {
    const TestItem& it = data.items[d.item];
    const std::string& caption =
        data.store->motions[it.motion].captions[d.caption].text;
    const RowMatrixXf& rows = variant.At({caption, d.length, -1}, source, name);
    if (rows.rows() != d.length)
      throw InputError(source,
                       name,
                       "entry \"" + caption + "\" has " +
                           std::to_string(rows.rows()) + " rows, expected " +
                           std::to_string(d.length));
    crops.push_back({&rows, 0, d.length});
  }
  return crops;
}

// The evaluator network on `device` in eval mode, and its extras.
Evaluator LoadEvaluator(const std::string& weights_path,
                        torch::Device device,
                        WeightsExtras* extras) {
  Evaluator model = LoadEvaluatorWeights(weights_path, extras);
  model->to(device);
  model->eval();
  if (extras->words.empty())
    throw InputError(weights_path, "/words", "the evaluator has no word table");
  return model;
}

// The test items of `store`, the evaluator's normalisation (its own, else the
// store's) and each item's captions as the text encoder reads them.
EvalData BuildEvalData(const stages::MotionStore& store,
                       const std::string& store_path,
                       const std::string& weights_path,
                       const Evaluator& model,
                       const WeightsExtras& extras,
                       int64_t* dropped) {
  EvalData data;
  data.store = &store;
  data.items = evaluate::BuildTestItems(store, stages::Split::kTest, dropped);
  const int64_t dim = model->sizes.dim_pose;
  if (dim != 263)
    throw InputError(weights_path,
                     "dim_pose",
                     "the evaluator reads " + std::to_string(dim) +
                         "-d motions; the store has 263-d features");
  const bool own_stats = extras.mean.size() == static_cast<size_t>(dim);
  data.mean =
      own_stats ? Eigen::Map<const Eigen::RowVectorXf>(extras.mean.data(), dim)
                : Eigen::RowVectorXf(store.mean.transpose());
  const Eigen::RowVectorXf std_dev =
      own_stats ? Eigen::Map<const Eigen::RowVectorXf>(extras.std.data(), dim)
                : Eigen::RowVectorXf(store.std.transpose());
  data.inv_std = std_dev.cwiseMax(1e-8f).cwiseInverse();
  for (const TestItem& it : data.items) {
    std::vector<TextInput> texts;
    const stages::MotionRecord& rec = store.motions[it.motion];
    for (size_t c = 0; c < rec.captions.size(); ++c) {
      texts.push_back(
          MakeTextInput(text::ParseTokens(store_path + ": motion " + rec.name,
                                          rec.captions[c].tokens),
                        extras.words));
    }
    data.texts.push_back(std::move(texts));
  }
  return data;
}

// The multimodality set of comand_matched: its stochastic draws embedded
// once, `groups` captions of `repeats` draws each (none: groups = 0).
struct MultimodalSet {
  RowMatrixXf embeddings;
  int64_t groups = 0, repeats = 0;
};

// Embeds the cache's multimodality variant, if it has one.
MultimodalSet EmbedMultimodal(const generate::GenerationCache& cache,
                              const std::string& cache_path,
                              Embedder* embed) {
  MultimodalSet set;
  if (!cache.variants.count(generate::kVariantMultimodal)) return set;
  const generate::CacheVariant& mm =
      cache.variants.at(generate::kVariantMultimodal);
  std::map<std::pair<std::string, int>, std::vector<int64_t>> groups;
  for (size_t k = 0; k < mm.keys.size(); ++k)
    groups[{mm.keys[k].caption, mm.keys[k].length}].push_back(k);
  std::vector<MotionCrop> crops;
  for (const auto& [group, members] : groups) {
    if (set.repeats == 0) set.repeats = static_cast<int64_t>(members.size());
    if (static_cast<int64_t>(members.size()) != set.repeats)
      throw InputError(cache_path,
                       generate::kVariantMultimodal,
                       "caption \"" + group.first + "\" has " +
                           std::to_string(members.size()) + " draws, not " +
                           std::to_string(set.repeats));
    for (int64_t k : members)
      crops.push_back({&mm.rows[k], 0, static_cast<int>(mm.rows[k].rows())});
  }
  set.groups = static_cast<int64_t>(groups.size());
  set.embeddings = embed->Motions(crops);
  return set;
}

// Per-replication values of every row: the real motions, each method and
// the multimodality of comand_matched.
struct Replications {
  RowValues real;
  std::map<std::string, RowValues> rows;
  std::vector<double> multimodality;
};

// Scores replication `r` of every row into `out`.
void ScoreReplication(int r,
                      const RunContext& ctx,
                      const evaluate::EvaluateOptions& options,
                      const EvalData& data,
                      const eval::ProtocolSettings& protocol,
                      const generate::GenerationCache& cache,
                      const std::string& cache_path,
                      const std::vector<std::string>& methods,
                      const MultimodalSet& mm,
                      Embedder* embed,
                      Replications* out) {
  std::vector<ItemDraw> a = evaluate::DrawPass(
      data.items, static_cast<int>(options.crops_per_item), ctx.seed, r, 0);
  std::vector<ItemDraw> b = evaluate::DrawPass(
      data.items, static_cast<int>(options.crops_per_item), ctx.seed, r, 1);
  a.resize(protocol.n_evaluated);
  b.resize(protocol.n_evaluated);
  // A draw's caption indexes its motion's captions, as data.texts does.
  std::vector<TextInput> texts;
  for (const ItemDraw& d : a) texts.push_back(data.texts[d.item][d.caption]);
  const RowMatrixXf text_a = embed->Texts(texts);
  const eval::Gaussian gt = eval::FitGaussian<float>(
      embed->Motions(RealCrops(data, b)), ctx.num_threads);
  // Diversity pairs from numpy's legacy generator seeded per replication
  // (the same pairs for every row of a replication).
  const uint32_t diversity_seed =
      static_cast<uint32_t>((ctx.seed + 1000003ull * (r + 1)) & 0xffffffffu);
  ScoreRow(text_a,
           embed->Motions(RealCrops(data, a)),
           gt,
           protocol,
           diversity_seed,
           ctx.num_threads,
           &out->real);
  for (const std::string& name : methods) {
    ScoreRow(text_a,
             embed->Motions(GeneratedCrops(
                 data, a, cache.variants.at(name), cache_path, name)),
             gt,
             protocol,
             diversity_seed,
             ctx.num_threads,
             &out->rows[name]);
  }
  if (mm.groups > 0) {
    eval::LegacyRandomState mm_rng(diversity_seed ^ 0x5a5a5a5au);
    out->multimodality.push_back(eval::MultiModality<float>(
        mm.embeddings,
        mm.repeats,
        std::min<int64_t>(protocol.mm_num_times, mm.repeats - 1),
        &mm_rng));
  }
}

// metrics.json: the protocol and each row's summary, multimodality included.
Json MetricsJson(const eval::ProtocolSettings& protocol,
                 const std::vector<std::string>& methods,
                 const Replications& reps,
                 const MultimodalSet& mm) {
  Json metrics;
  metrics["replications"] = protocol.replications;
  metrics["protocol"] = protocol.ToJson();
  metrics["real"] = reps.real.Summary();
  for (const std::string& name : methods) {
    // A row without replications summarises nothing, as before.
    const auto it = reps.rows.find(name);
    Json row = (it != reps.rows.end() ? it->second : RowValues()).Summary();
    if (name == generate::kVariantMatched && !reps.multimodality.empty()) {
      const eval::MeanInterval m = eval::MeanAndInterval(reps.multimodality);
      row["multimodality"] = m.mean;
      row["multimodality_ci"] = m.ci;
      row["multimodality_set"] = {{"texts", mm.groups},
                                  {"repeats", mm.repeats}};
      row["per_replication"]["multimodality"] = reps.multimodality;
    } else if (name == generate::kVariantPlain) {
      // A deterministic generator: every repeat is the same motion.
      row["multimodality"] = 0.0;
      row["multimodality_ci"] = 0.0;
      row["deterministic"] = true;
    } else {
      // generate.multimodality was off: no stochastic draws to measure.
      row["multimodality"] = 0.0;
      row["multimodality_ci"] = 0.0;
      row["multimodality_measured"] = false;
    }
    metrics[name] = row;
  }
  return metrics;
}

// The stage's summary: the real row and each multi-action setting's
// segment accuracies.
Json StageSummary(const EvalData& data,
                  const eval::ProtocolSettings& protocol,
                  const Json& metrics,
                  const Json& multiaction) {
  const Json& rp = metrics["real"]["r_precision"];
  Json summary = {{"test_items", data.items.size()},
                  {"pool", protocol.pool},
                  {"real_r_precision_top3", rp[2]},
                  {"real_fid", metrics["real"]["fid"]},
                  {"real_diversity", metrics["real"]["diversity"]},
                  {"real_matching_score", metrics["real"]["matching_score"]}};
  for (const Json& row : multiaction["settings"]) {
    const std::string n =
        std::to_string(row["actions_per_sequence"].get<int>());
    summary["multiaction_" + n + "_comand_segment_accuracy"] =
        row["comand"]["segment_accuracy"];
    summary["multiaction_" + n + "_crossfade_segment_accuracy"] =
        row["crossfade"]["segment_accuracy"];
  }
  return summary;
}

}  // namespace

StageReport RunEvaluateStage(const RunContext& ctx) {
  const evaluate::EvaluateOptions options =
      evaluate::ReadEvaluateOptions(ctx.config->Section("evaluate"));
  const torch::Device device =
      torch_stages::ParseDevice(ctx.config_path, ctx.device);

  const std::string store_path =
      (ctx.InputDir("ingest") / "motions.h5").string();
  const stages::MotionStore store = stages::ReadMotionStore(store_path);
  const std::string weights_path =
      (ctx.InputDir("evaluator") / "weights.h5").string();
  WeightsExtras extras;
  Evaluator model = LoadEvaluator(weights_path, device, &extras);
  int64_t dropped = 0;
  const EvalData data =
      BuildEvalData(store, store_path, weights_path, model, extras, &dropped);

  const eval::ProtocolSettings protocol =
      eval::ComputeProtocolSettings(static_cast<int64_t>(data.items.size()),
                                    options.crops_per_item,
                                    model->sizes.embedding_size,
                                    options.replications);
  LOG(INFO) << "evaluate: " << data.items.size() << " test items (" << dropped
            << " dropped for length), pool " << protocol.pool << ", "
            << protocol.n_evaluated << " rows per pass, "
            << protocol.diversity_times << " diversity pairs, "
            << protocol.replications << " replications";

  Embedder embed(model, extras.words, data, options.batch_size, device);
  // The generation cache after IK: the method rows.
  const std::string cache_path = (ctx.InputDir("ik") / "cache.h5").string();
  const generate::GenerationCache cache =
      generate::ReadGenerationCache(cache_path);
  std::vector<std::string> methods;
  for (const char* name : {generate::kVariantPlain, generate::kVariantMatched})
    if (cache.variants.count(name)) methods.push_back(name);
  // Multimodality of comand_matched: the stochastic draws, embedded once;
  // each replication redraws only the pairs (evaluation.md §11.1).
  const MultimodalSet mm = EmbedMultimodal(cache, cache_path, &embed);

  Replications reps;
  Progress progress("evaluate replications", protocol.replications);
  for (int r = 0; r < protocol.replications; ++r) {
    ScoreReplication(r,
                     ctx,
                     options,
                     data,
                     protocol,
                     cache,
                     cache_path,
                     methods,
                     mm,
                     &embed,
                     &reps);
    progress.Advance(1);
  }
  progress.Finish();

  Json metrics = MetricsJson(protocol, methods, reps, mm);
  metrics["evaluator"] = {{"weights", extras.source},
                          {"embedding_size", model->sizes.embedding_size},
                          {"dim_word", model->sizes.dim_word}};
  WriteJson((ctx.stage_dir / "metrics.json").string(), metrics);
  WriteFileAtomic((ctx.stage_dir / "table3.md").string(),
                  report::FormatTable3(metrics, "evaluate/metrics.json"));

  const Json multiaction =
      RunMultiAction(ctx, options.multiaction, *data.store);

  StageReport report;
  report.num_items = static_cast<int64_t>(data.items.size());
  report.num_skipped = dropped;
  report.outputs = {
      "metrics.json", "table3.md", "multiaction.json", "multiaction.md"};
  report.summary = StageSummary(data, protocol, metrics, multiaction);
  return report;
}

}  // namespace comand::eval_torch

COMAND_STAGE_RUN(evaluate, ::comand::eval_torch::RunEvaluateStage)
