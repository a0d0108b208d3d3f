#include "stages/evaluate/torch/multiaction_eval.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glog/logging.h>
#include <torch/torch.h>

#include "eval/multiaction.h"
#include "eval/torch/action_classifier.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/logging.h"
#include "stages/evaluate/multiaction_table.h"
#include "stages/generate/torch/synthesis.h"
#include "stages/l2m/torch/l2m_model.h"
#include "stages/l2m/torch/l2m_stage.h"
#include "stages/matching/timeline.h"
#include "stages/nn/torch_runtime.h"
#include "stages/windows/windows.h"

namespace comand::eval_torch {
namespace {

using stages::kMotionFeatureDims;
constexpr double kFps = 20.0;

// Windows [N, Tw, 67] (time-major for the GRU) of `set` rows `indices`.
torch::Tensor WindowTensor(const stages::MotionStore& store,
                           const stages::WindowSet& set,
                           const std::vector<int64_t>& indices,
                           int window_length) {
  std::vector<const RowMatrixXf*> features;
  for (const auto& m : store.motions) features.push_back(&m.features);
  std::vector<float> flat = stages::GatherWindows(
      features, store.mean, store.std, set, indices, window_length);
  const int64_t n = static_cast<int64_t>(indices.size());
  return torch::from_blob(flat.data(),
                          {n, kMotionFeatureDims, window_length},
                          torch::kFloat32)
      .permute({0, 2, 1})
      .contiguous();
}

// The classifier's view of 2 s windows of a normalised [T, 67] sequence,
// centred at `centres` (edge frames repeated).
torch::Tensor SequenceWindows(const RowMatrixXf& normalised,
                              const std::vector<int>& centres,
                              int window_length) {
  const int half = window_length / 2;
  const int64_t t_max = normalised.rows() - 1;
  torch::Tensor out = torch::empty(
      {int64_t(centres.size()), window_length, kMotionFeatureDims});
  float* p = out.data_ptr<float>();
  for (int c : centres) {
    for (int k = -half; k <= half; ++k) {
      const int64_t t = std::clamp<int64_t>(c + k, 0, t_max);
      std::copy_n(normalised.row(t).data(), kMotionFeatureDims, p);
      p += kMotionFeatureDims;
    }
  }
  return out;
}

struct Labelled {
  std::vector<int64_t> rows;    // window indices
  std::vector<int64_t> labels;  // class ids
};

// Window rows of `set` whose motion has a label known to `classes`.
Labelled LabelledRows(const stages::MotionStore& store,
                      const stages::WindowSet& set,
                      const std::map<int, int64_t>& classes) {
  Labelled l;
  for (int64_t i = 0; i < set.size(); ++i) {
    const int label = store.motions[set.motion[i]].content;
    const auto it = classes.find(label);
    if (it == classes.end()) continue;
    l.rows.push_back(i);
    l.labels.push_back(it->second);
  }
  return l;
}

// Sums of one method over the sequences of a setting.
struct MethodTally {
  int64_t segments = 0, correct = 0, sequences = 0, all_correct = 0;
  double transition = 0, within = 0, skate = 0, contact = 0;

  void Add(const std::vector<int64_t>& predicted,
           const std::vector<int64_t>& truth,
           const RowMatrixXf& joints,
           const std::vector<int>& boundaries) {
    bool all = true;
    for (size_t s = 0; s < truth.size(); ++s) {
      ++segments;
      correct += predicted[s] == truth[s];
      all = all && predicted[s] == truth[s];
    }
    ++sequences;
    all_correct += all;
    const double half = evaluate::MultiActionOptions::kBoundarySeconds * kFps;
    const eval::JerkSplit j =
        eval::JerkAroundBoundaries(joints, boundaries, kFps, half);
    transition += j.transition;
    within += j.within;
    const eval::FootSkate f = eval::FootSkating(
        joints, kFps, evaluate::MultiActionOptions::kFootHeight);
    skate += f.speed;
    contact += f.contact_share;
  }

  Json ToJson() const {
    const double n = std::max<int64_t>(1, sequences);
    return {
        {"segment_accuracy", double(correct) / std::max<int64_t>(1, segments)},
        {"sequence_accuracy", all_correct / n},
        {"transition_jerk", within > 0 ? transition / within : 0.0},
        {"jerk_near_boundary", transition / n},
        {"jerk_within_segment", within / n},
        {"foot_skating", skate / n},
        {"foot_contact_share", contact / n},
        {"segments", segments}};
  }
};

// Latent rows of an action's cluster: all members (what compose draws) and
// the baseline's candidates (members of the action's label, preferring
// held-out motions and motions of at least one clip length).
struct ClusterMembers {
  std::vector<int32_t> all, real;
};

}  // namespace

Json RunMultiAction(const RunContext& ctx,
                    const evaluate::MultiActionOptions& options,
                    const stages::MotionStore& store) {
  const std::string json_path = (ctx.stage_dir / "multiaction.json").string();
  const std::string md_path = (ctx.stage_dir / "multiaction.md").string();
  Json out;
  out["segment_seconds"] = evaluate::MultiActionOptions::kSegmentSeconds;
  out["fade_seconds"] = evaluate::MultiActionOptions::kFadeSeconds;
  out["settings"] = Json::array();
  auto finish = [&](const std::string& skipped) {
    if (!skipped.empty()) {
      out["skipped"] = skipped;
      LOG(WARNING) << "evaluate: multi-action scoring skipped: " << skipped;
    }
    WriteJson(json_path, out);
    WriteFileAtomic(md_path, report::FormatMultiActionTable(out));
    return out;
  };
  if (!options.enabled) return finish("evaluate.multiaction is false");
  if (store.content_names.empty())
    return finish("the motions carry no content/action labels");

  // Windows of the classifier.
  const std::string windows_path =
      (ctx.InputDir("windows") / "windows.h5").string();
  stages::WindowSet train;
  int window_length = 0;
  {
    const Hdf5Reader r(windows_path);
    train.motion = r.ReadI32("/train/motion");
    train.centre = r.ReadI32("/train/centre", {train.size()});
    train.clamped = r.ReadI32("/train/clamped", {train.size()});
    window_length = std::stoi(r.ReadAttribute("/", "window_length"));
  }
  for (int32_t m : train.motion) {
    if (m < 0 || m >= int32_t(store.motions.size()))
      throw InputError(windows_path, "/train/motion", "motion out of range");
  }
  std::map<int, int64_t> classes;  // content label → class id
  for (int32_t m : train.motion) {
    const int label = store.motions[m].content;
    if (label >= 0) classes.emplace(label, 0);
  }
  if (classes.size() < 2)
    return finish("fewer than two labels among the training windows");
  {
    int64_t id = 0;
    for (auto& [label, c] : classes) c = id++;
  }
  Labelled train_rows = LabelledRows(store, train, classes);
  if (int64_t(train_rows.rows.size()) > kMaxTrainWindows) {
    std::mt19937_64 rng(ctx.seed ^ 0x243f6a8885a308d3ull);
    std::vector<int64_t> order(train_rows.rows.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = int64_t(i);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(kMaxTrainWindows);
    std::sort(order.begin(), order.end());
    Labelled kept;
    for (int64_t i : order) {
      kept.rows.push_back(train_rows.rows[i]);
      kept.labels.push_back(train_rows.labels[i]);
    }
    train_rows = std::move(kept);
  }
  stages::WindowSet heldout;
  for (int32_t m = 0; m < int32_t(store.motions.size()); ++m) {
    if (store.motions[m].split != stages::Split::kTrain)
      stages::AddLatentWindows(
          m, store.motions[m].features.rows(), window_length, &heldout);
  }
  const Labelled heldout_rows = LabelledRows(store, heldout, classes);

  // Actions: clusters whose members carry a dominant label.
  const std::string clusters_path =
      (ctx.InputDir("clusters") / "clusters.h5").string();
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  const torch_stages::LatentTable table =
      torch_stages::ReadLatentTable(latents_path);
  if (table.motion_offset.size() != store.motions.size() + 1)
    throw InputError(
        latents_path, "/motion_offset", "does not match the store");
  std::vector<int32_t> assignment, window_index;
  {
    const Hdf5Reader r(clusters_path);
    assignment = r.ReadI32("/assignment");
    window_index = r.ReadI32("/window_index", {int64_t(assignment.size())});
  }
  const std::vector<std::string> names = matching::ReadClusterNames(
      (ctx.InputDir("clusters") / "report.json").string());
  const int k = static_cast<int>(names.size());
  std::vector<int32_t> row_motion(table.norm.rows(), -1);
  for (size_t m = 0; m + 1 < table.motion_offset.size(); ++m)
    for (int64_t r = table.motion_offset[m]; r < table.motion_offset[m + 1];
         ++r)
      row_motion[r] = static_cast<int32_t>(m);
  std::vector<int32_t> member_label(assignment.size(), -1);
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int32_t row = window_index[i];
    if (row < 0 || row >= table.norm.rows())
      throw InputError(
          clusters_path,
          "/window_index",
          "row " + std::to_string(row) + " is not in " + latents_path);
    const int label = store.motions[row_motion[row]].content;
    if (classes.count(label)) member_label[i] = label;
  }
  const std::vector<eval::ActionChoice> actions =
      eval::DominantActions(assignment, member_label, k, options.min_share);
  const int64_t clip_frames =
      std::llround((evaluate::MultiActionOptions::kSegmentSeconds +
                    evaluate::MultiActionOptions::kFadeSeconds) *
                   kFps);
  std::vector<ClusterMembers> members(actions.size());
  Json action_rows = Json::array();
  for (size_t a = 0; a < actions.size(); ++a) {
    // Baseline candidates in tiers: held-out (val/test) motions the
    // classifier never saw, long enough for a whole clip, first.
    std::vector<int32_t> tiers[4];
    for (size_t i = 0; i < assignment.size(); ++i) {
      if (assignment[i] != actions[a].cluster) continue;
      members[a].all.push_back(window_index[i]);
      if (member_label[i] != actions[a].label) continue;
      const stages::MotionRecord& m =
          store.motions[row_motion[window_index[i]]];
      const bool heldout = m.split != stages::Split::kTrain;
      const bool whole = m.features.rows() >= clip_frames;
      tiers[(heldout ? 0 : 2) + (whole ? 0 : 1)].push_back(window_index[i]);
    }
    for (const auto& tier : tiers) {
      if (!tier.empty()) {
        members[a].real = tier;
        break;
      }
    }
    action_rows.push_back({{"cluster", actions[a].cluster},
                           {"name", names[actions[a].cluster]},
                           {"label", store.content_names[actions[a].label]},
                           {"share", actions[a].share},
                           {"size", actions[a].size}});
  }
  out["actions"] = action_rows;
  out["min_share"] = options.min_share;
  if (actions.size() < 2)
    return finish("fewer than two clusters have a dominant label (share >= " +
                  std::to_string(options.min_share) + ")");

  const torch::Device device = torch_stages::ParseDevice("device", ctx.device);
  ActionClassifierOptions co;
  co.hidden = options.classifier_hidden;
  co.steps = options.classifier_steps;
  LOG(INFO) << "evaluate: action classifier on " << train_rows.rows.size()
            << " windows, " << classes.size() << " labels, " << co.steps
            << " steps";
  ClassifierFit fit = TrainActionClassifier(
      WindowTensor(store, train, train_rows.rows, window_length),
      torch::tensor(train_rows.labels),
      static_cast<int64_t>(classes.size()),
      co,
      ctx.seed,
      device);
  double heldout_accuracy = 0.0;
  if (!heldout_rows.rows.empty()) {
    const std::vector<int64_t> p = PredictActions(
        fit.model,
        WindowTensor(store, heldout, heldout_rows.rows, window_length));
    int64_t correct = 0;
    for (size_t i = 0; i < p.size(); ++i)
      correct += p[i] == heldout_rows.labels[i];
    heldout_accuracy = double(correct) / p.size();
  }
  Json labels = Json::array();
  for (const auto& [label, c] : classes)
    labels.push_back(store.content_names[label]);
  out["classifier"] = {{"model", "2-layer GRU"},
                       {"hidden", co.hidden},
                       {"steps", co.steps},
                       {"labels", labels},
                       {"train_windows", train_rows.rows.size()},
                       {"heldout_windows", heldout_rows.rows.size()},
                       {"first_loss", fit.first_loss},
                       {"final_loss", fit.final_loss},
                       {"train_accuracy", fit.train_accuracy},
                       {"heldout_accuracy", heldout_accuracy}};

  torch_stages::L2mModel l2m =
      torch_stages::LoadL2mModel(ctx.InputDir("l2m").string());
  l2m->to(device);
  const int seg = static_cast<int>(
      std::llround(evaluate::MultiActionOptions::kSegmentSeconds * kFps));
  const int fade = static_cast<int>(
      std::llround(evaluate::MultiActionOptions::kFadeSeconds * kFps));
  const int seg_latents = seg / 20;
  const int64_t settings =
      std::min<int64_t>(3, static_cast<int64_t>(actions.size())) - 1;
  Progress progress("multi-action sequences", settings * options.sequences);
  for (int n = 2; n <= 3 && n <= int(actions.size()); ++n) {
    const auto combos = eval::DrawCombinations(
        int(actions.size()), n, int(options.sequences), ctx.seed + 7919 * n);
    MethodTally comand, crossfade;
    std::vector<int> boundaries, centres;
    for (int s = 0; s < n; ++s) {
      centres.push_back(s * seg + seg / 2);
      if (s > 0) boundaries.push_back(s * seg);
    }
    for (size_t c = 0; c < combos.size(); ++c) {
      const uint64_t seq_seed =
          torch_stages::SegmentSeed(ctx.seed ^ (uint64_t(n) << 32), int(c));
      std::vector<int64_t> truth;
      RowMatrixXf latents(int64_t(n) * seg_latents, table.dim());
      std::vector<RowMatrixXf> clips;
      for (int s = 0; s < n; ++s) {
        const int a = combos[c][s];
        truth.push_back(classes.at(actions[a].label));
        const int32_t row =
            torch_stages::DrawSegmentMember(members[a].all, seq_seed, s);
        for (int j = 0; j < seg_latents; ++j)
          latents.row(s * seg_latents + j) = table.norm.row(row);
        // The baseline's real clip: raw 67-d rows around a member window.
        const int32_t real = torch_stages::DrawSegmentMember(
            members[a].real, seq_seed ^ 0xc3a5c85c97cb3127ull, s);
        const stages::MotionRecord& motion = store.motions[row_motion[real]];
        const int64_t frames = motion.features.rows();
        const int64_t j = real - table.motion_offset[row_motion[real]];
        const int64_t centre = std::min<int64_t>(20 * j + 10, frames - 1);
        int64_t first = centre - clip_frames / 2;
        first = std::clamp<int64_t>(
            first, 0, std::max<int64_t>(0, frames - clip_frames));
        RowMatrixXf clip(clip_frames, kMotionFeatureDims);
        for (int64_t t = 0; t < clip_frames; ++t)
          clip.row(t) = motion.features.row(std::min(first + t, frames - 1))
                            .head(kMotionFeatureDims);
        clips.push_back(std::move(clip));
      }
      // COMAND: one decode of the whole sequence.
      torch::Tensor decoded;
      {
        torch::NoGradGuard no_grad;
        decoded = torch_stages::DecodeLatents(
            l2m,
            torch::from_blob(latents.data(),
                             {latents.rows(), latents.cols()},
                             torch::kFloat32)
                .clone()
                .to(device),
            int64_t(n) * seg);
      }
      const torch::Tensor x = decoded.to(torch::kCPU).contiguous();
      RowMatrixXf generated(x.size(0), x.size(1));
      std::copy_n(x.data_ptr<float>(), generated.size(), generated.data());
      comand.Add(
          PredictActions(fit.model,
                         SequenceWindows(generated, centres, window_length)),
          truth,
          torch_stages::MotionFeaturesToJoints(
              generated, store, "multiaction sequence"),
          boundaries);
      // Baseline: cross-faded real clips.
      const RowMatrixXf raw = eval::CrossFadeConcat(clips, seg, fade);
      RowMatrixXf normalised = raw;
      for (int d = 0; d < kMotionFeatureDims; ++d)
        normalised.col(d) = (raw.col(d).array() - store.mean[d]) / store.std[d];
      crossfade.Add(
          PredictActions(fit.model,
                         SequenceWindows(normalised, centres, window_length)),
          truth,
          torch_stages::MotionFeaturesToJoints(
              normalised, store, "multiaction baseline"),
          boundaries);
      progress.Advance(1);
    }
    out["settings"].push_back({{"actions_per_sequence", n},
                               {"sequences", combos.size()},
                               {"comand", comand.ToJson()},
                               {"crossfade", crossfade.ToJson()}});
  }
  progress.Finish();
  return finish("");
}

}  // namespace comand::eval_torch
