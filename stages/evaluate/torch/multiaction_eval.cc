#include "stages/evaluate/torch/multiaction_eval.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glog/logging.h>
#include <torch/types.h>
#include <torch/utils.h>

#include "eval/multiaction.h"
#include "eval/torch/action_classifier.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/frame_rate.h"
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

// The classifier's training windows (/train of windows.h5) and their length.
struct TrainWindows {
  stages::WindowSet set;
  int window_length = 0;
};

// Reads the training windows and checks their motions against the store.
TrainWindows ReadTrainWindows(const RunContext& ctx,
                              const stages::MotionStore& store) {
  const std::string windows_path =
      (ctx.InputDir("windows") / "windows.h5").string();
  TrainWindows w;
  {
    const Hdf5Reader r(windows_path);
    w.set.motion = r.ReadI32("/train/motion");
    w.set.centre = r.ReadI32("/train/centre", {w.set.size()});
    w.set.clamped = r.ReadI32("/train/clamped", {w.set.size()});
    w.window_length = std::stoi(r.ReadAttribute("/", "window_length"));
  }
  for (int32_t m : w.set.motion) {
    if (m < 0 || m >= int32_t(store.motions.size()))
      throw InputError(windows_path, "/train/motion", "motion out of range");
  }
  return w;
}

// Content label → class id, numbered in label order, of the labels that the
// training windows' motions carry.
std::map<int, int64_t> ClassIds(const stages::MotionStore& store,
                                const stages::WindowSet& train) {
  std::map<int, int64_t> classes;
  for (int32_t m : train.motion) {
    const int label = store.motions[m].content;
    if (label >= 0) classes.emplace(label, 0);
  }
  int64_t id = 0;
  for (auto& [label, c] : classes) c = id++;
  return classes;
}

// At most kMaxTrainWindows of `rows`, drawn with the seed, in index order.
Labelled CapTrainRows(Labelled rows, uint64_t seed) {
  if (int64_t(rows.rows.size()) <= kMaxTrainWindows) return rows;
  std::mt19937_64 rng(seed ^ 0x243f6a8885a308d3ull);
  std::vector<int64_t> order(rows.rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int64_t(i);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(kMaxTrainWindows);
  std::sort(order.begin(), order.end());
  Labelled kept;
  for (int64_t i : order) {
    kept.rows.push_back(rows.rows[i]);
    kept.labels.push_back(rows.labels[i]);
  }
  return kept;
}

// Every latent window of the held-out (val/test) motions.
stages::WindowSet HeldoutWindows(const stages::MotionStore& store,
                                 int window_length) {
  stages::WindowSet heldout;
  for (int32_t m = 0; m < int32_t(store.motions.size()); ++m) {
    if (store.motions[m].split != stages::Split::kTrain)
      stages::AddLatentWindows(
          m, store.motions[m].features.rows(), window_length, &heldout);
  }
  return heldout;
}

// Frames of one baseline clip: a segment and its cross-fade.
int64_t ClipFrames() {
  return std::llround((evaluate::MultiActionOptions::kSegmentSeconds +
                       evaluate::MultiActionOptions::kFadeSeconds) *
                      kFps);
}

// The actions (clusters whose members carry a dominant label) and what the
// sequences draw from them.
struct ActionSet {
  torch_stages::LatentTable table;
  std::vector<int32_t> row_motion;  // latent row → motion
  std::vector<eval::ActionChoice> actions;
  std::vector<ClusterMembers> members;  // per action
  Json rows = Json::array();            // the report's "actions"
};

// Motion index of each latent row of `table`.
std::vector<int32_t> RowMotions(const torch_stages::LatentTable& table) {
  std::vector<int32_t> row_motion(table.norm.rows(), -1);
  for (size_t m = 0; m + 1 < table.motion_offset.size(); ++m)
    for (int64_t r = table.motion_offset[m]; r < table.motion_offset[m + 1];
         ++r)
      row_motion[r] = static_cast<int32_t>(m);
  return row_motion;
}

// Fills the members, baseline candidates and report rows of `set`'s actions
// from the clusters' assignment of latent rows `window_index`.
void CollectMembers(const stages::MotionStore& store,
                    const std::vector<int32_t>& assignment,
                    const std::vector<int32_t>& window_index,
                    const std::vector<int32_t>& member_label,
                    const std::vector<std::string>& names,
                    ActionSet* set) {
  const int64_t clip_frames = ClipFrames();
  set->members.resize(set->actions.size());
  for (size_t a = 0; a < set->actions.size(); ++a) {
    const eval::ActionChoice& action = set->actions[a];
    // Baseline candidates in tiers: held-out (val/test) motions the
    // classifier never saw, long enough for a whole clip, first.
    std::vector<int32_t> tiers[4];
    for (size_t i = 0; i < assignment.size(); ++i) {
      if (assignment[i] != action.cluster) continue;
      set->members[a].all.push_back(window_index[i]);
      if (member_label[i] != action.label) continue;
      const stages::MotionRecord& m =
          store.motions[set->row_motion[window_index[i]]];
      const bool heldout = m.split != stages::Split::kTrain;
      const bool whole = m.features.rows() >= clip_frames;
      tiers[(heldout ? 0 : 2) + (whole ? 0 : 1)].push_back(window_index[i]);
    }
    for (const auto& tier : tiers) {
      if (!tier.empty()) {
        set->members[a].real = tier;
        break;
      }
    }
    set->rows.push_back({{"cluster", action.cluster},
                         {"name", names[action.cluster]},
                         {"label", store.content_names[action.label]},
                         {"share", action.share},
                         {"size", action.size}});
  }
}

// Reads the latents and clusters and picks the actions among `classes`.
ActionSet ReadActions(const RunContext& ctx,
                      const evaluate::MultiActionOptions& options,
                      const stages::MotionStore& store,
                      const std::map<int, int64_t>& classes) {
  const std::string clusters_path =
      (ctx.InputDir("clusters") / "clusters.h5").string();
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  ActionSet set;
  set.table = torch_stages::ReadLatentTable(latents_path);
  if (set.table.motion_offset.size() != store.motions.size() + 1)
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
  set.row_motion = RowMotions(set.table);
  std::vector<int32_t> member_label(assignment.size(), -1);
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int32_t row = window_index[i];
    if (row < 0 || row >= set.table.norm.rows())
      throw InputError(
          clusters_path,
          "/window_index",
          "row " + std::to_string(row) + " is not in " + latents_path);
    const int label = store.motions[set.row_motion[row]].content;
    if (classes.count(label)) member_label[i] = label;
  }
  set.actions =
      eval::DominantActions(assignment, member_label, k, options.min_share);
  CollectMembers(store, assignment, window_index, member_label, names, &set);
  return set;
}

// Share of the held-out windows the classifier labels right (0 if none).
double HeldoutAccuracy(ActionClassifier& model,
                       const stages::MotionStore& store,
                       const stages::WindowSet& heldout,
                       const Labelled& heldout_rows,
                       int window_length) {
  if (heldout_rows.rows.empty()) return 0.0;
  const std::vector<int64_t> p = PredictActions(
      model, WindowTensor(store, heldout, heldout_rows.rows, window_length));
  int64_t correct = 0;
  for (size_t i = 0; i < p.size(); ++i)
    correct += p[i] == heldout_rows.labels[i];
  return double(correct) / p.size();
}

// The report's "classifier" entry.
Json ClassifierJson(const ActionClassifierOptions& co,
                    const std::map<int, int64_t>& classes,
                    const stages::MotionStore& store,
                    const Labelled& train_rows,
                    const Labelled& heldout_rows,
                    const ClassifierFit& fit,
                    double heldout_accuracy) {
  Json labels = Json::array();
  for (const auto& [label, c] : classes)
    labels.push_back(store.content_names[label]);
  return {{"model", "2-layer GRU"},
          {"hidden", co.hidden},
          {"steps", co.steps},
          {"labels", labels},
          {"train_windows", train_rows.rows.size()},
          {"heldout_windows", heldout_rows.rows.size()},
          {"first_loss", fit.first_loss},
          {"final_loss", fit.final_loss},
          {"train_accuracy", fit.train_accuracy},
          {"heldout_accuracy", heldout_accuracy}};
}

// One drawn sequence of n actions: the latent timeline COMAND decodes, the
// baseline's real clips and the true class of each segment.
struct DrawnSequence {
  std::vector<int64_t> truth;
  RowMatrixXf latents;
  std::vector<RowMatrixXf> clips;
};

// Scores multi-action sequences of COMAND and the cross-fade baseline.
class SequenceScorer {
 public:
  SequenceScorer(const stages::MotionStore& store,
                 const ActionSet& set,
                 const std::map<int, int64_t>& classes,
                 ActionClassifier classifier,
                 torch_stages::L2mModel l2m,
                 torch::Device device,
                 int window_length)
      : store_(store),
        set_(set),
        classes_(classes),
        classifier_(std::move(classifier)),
        l2m_(std::move(l2m)),
        device_(device),
        window_length_(window_length) {}

  // The report's settings row of `combos`, sequences of `n` actions each.
  Json ScoreSetting(int n,
                    const std::vector<std::vector<int>>& combos,
                    uint64_t seed,
                    Progress* progress) {
    MethodTally comand, crossfade;
    std::vector<int> boundaries, centres;
    for (int s = 0; s < n; ++s) {
      centres.push_back(s * seg_ + seg_ / 2);
      if (s > 0) boundaries.push_back(s * seg_);
    }
    for (size_t c = 0; c < combos.size(); ++c) {
      const uint64_t seq_seed =
          torch_stages::SegmentSeed(seed ^ (uint64_t(n) << 32), int(c));
      const DrawnSequence d = Draw(combos[c], seq_seed);
      const RowMatrixXf generated = Decode(d.latents, int64_t(n) * seg_);
      comand.Add(Predict(generated, centres),
                 d.truth,
                 torch_stages::MotionFeaturesToJoints(
                     generated, store_, "multiaction sequence"),
                 boundaries);
      const RowMatrixXf normalised = CrossFade(d.clips);
      crossfade.Add(Predict(normalised, centres),
                    d.truth,
                    torch_stages::MotionFeaturesToJoints(
                        normalised, store_, "multiaction baseline"),
                    boundaries);
      progress->Advance(1);
    }
    return {{"actions_per_sequence", n},
            {"sequences", combos.size()},
            {"comand", comand.ToJson()},
            {"crossfade", crossfade.ToJson()}};
  }

 private:
  // Draws the members of the actions `combo` with `seq_seed`.
  DrawnSequence Draw(const std::vector<int>& combo, uint64_t seq_seed) const {
    const int n = static_cast<int>(combo.size());
    DrawnSequence d;
    d.latents.resize(int64_t(n) * seg_latents_, set_.table.dim());
    for (int s = 0; s < n; ++s) {
      const int a = combo[s];
      d.truth.push_back(classes_.at(set_.actions[a].label));
      const int32_t row =
          torch_stages::DrawSegmentMember(set_.members[a].all, seq_seed, s);
      for (int j = 0; j < seg_latents_; ++j)
        d.latents.row(s * seg_latents_ + j) = set_.table.norm.row(row);
      const int32_t real = torch_stages::DrawSegmentMember(
          set_.members[a].real, seq_seed ^ 0xc3a5c85c97cb3127ull, s);
      d.clips.push_back(RealClip(real));
    }
    return d;
  }

  // The baseline's real clip: raw 67-d rows around member window `real`.
  RowMatrixXf RealClip(int32_t real) const {
    const stages::MotionRecord& motion = store_.motions[set_.row_motion[real]];
    const int64_t frames = motion.features.rows();
    const int64_t j = real - set_.table.motion_offset[set_.row_motion[real]];
    const int64_t centre = std::min<int64_t>(
        kFramesPerSecond * j + kFramesPerSecond / 2, frames - 1);
    int64_t first = centre - clip_frames_ / 2;
    first = std::clamp<int64_t>(
        first, 0, std::max<int64_t>(0, frames - clip_frames_));
    RowMatrixXf clip(clip_frames_, kMotionFeatureDims);
    for (int64_t t = 0; t < clip_frames_; ++t)
      clip.row(t) = motion.features.row(std::min(first + t, frames - 1))
                        .head(kMotionFeatureDims);
    return clip;
  }

  // COMAND: one decode of the whole latent timeline → normalised [frames, 67].
  RowMatrixXf Decode(const RowMatrixXf& latents, int64_t frames) {
    torch::Tensor decoded;
    {
      torch::NoGradGuard no_grad;
      // from_blob only reads here: the clone copies before anything writes.
      decoded = torch_stages::DecodeLatents(
          l2m_,
          torch::from_blob(const_cast<float*>(latents.data()),
                           {latents.rows(), latents.cols()},
                           torch::kFloat32)
              .clone()
              .to(device_),
          frames);
    }
    const torch::Tensor x = decoded.to(torch::kCPU).contiguous();
    RowMatrixXf generated(x.size(0), x.size(1));
    std::copy_n(x.data_ptr<float>(), generated.size(), generated.data());
    return generated;
  }

  // Baseline: the cross-faded real clips, normalised as the store's motions.
  RowMatrixXf CrossFade(const std::vector<RowMatrixXf>& clips) const {
    const RowMatrixXf raw = eval::CrossFadeConcat(clips, seg_, fade_);
    RowMatrixXf normalised = raw;
    for (int d = 0; d < kMotionFeatureDims; ++d)
      normalised.col(d) = (raw.col(d).array() - store_.mean[d]) / store_.std[d];
    return normalised;
  }

  // The classifier's label of the window around each segment centre.
  std::vector<int64_t> Predict(const RowMatrixXf& normalised,
                               const std::vector<int>& centres) {
    return PredictActions(classifier_,
                          SequenceWindows(normalised, centres, window_length_));
  }

  const stages::MotionStore& store_;
  const ActionSet& set_;
  const std::map<int, int64_t>& classes_;
  ActionClassifier classifier_;
  torch_stages::L2mModel l2m_;
  torch::Device device_;
  int window_length_;
  const int seg_ = static_cast<int>(
      std::llround(evaluate::MultiActionOptions::kSegmentSeconds * kFps));
  const int fade_ = static_cast<int>(
      std::llround(evaluate::MultiActionOptions::kFadeSeconds * kFps));
  const int seg_latents_ = seg_ / 20;
  const int64_t clip_frames_ = ClipFrames();
};

// Scores sequences of 2 and 3 actions for COMAND and the baseline into
// out["settings"].
void ScoreSequences(const RunContext& ctx,
                    const evaluate::MultiActionOptions& options,
                    const stages::MotionStore& store,
                    const ActionSet& set,
                    const std::map<int, int64_t>& classes,
                    const ActionClassifier& classifier,
                    int window_length,
                    torch::Device device,
                    Json* out) {
  torch_stages::L2mModel l2m =
      torch_stages::LoadL2mModel(ctx.InputDir("l2m").string());
  l2m->to(device);
  SequenceScorer scorer(
      store, set, classes, classifier, l2m, device, window_length);
  const int64_t settings =
      std::min<int64_t>(3, static_cast<int64_t>(set.actions.size())) - 1;
  Progress progress("multi-action sequences", settings * options.sequences);
  for (int n = 2; n <= 3 && n <= int(set.actions.size()); ++n) {
    const auto combos = eval::DrawCombinations(int(set.actions.size()),
                                               n,
                                               int(options.sequences),
                                               ctx.seed + 7919 * n);
    (*out)["settings"].push_back(
        scorer.ScoreSetting(n, combos, ctx.seed, &progress));
  }
  progress.Finish();
}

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
  const TrainWindows train_windows = ReadTrainWindows(ctx, store);
  const stages::WindowSet& train = train_windows.set;
  const int window_length = train_windows.window_length;
  const std::map<int, int64_t> classes = ClassIds(store, train);
  if (classes.size() < 2)
    return finish("fewer than two labels among the training windows");
  const Labelled train_rows =
      CapTrainRows(LabelledRows(store, train, classes), ctx.seed);
  const stages::WindowSet heldout = HeldoutWindows(store, window_length);
  const Labelled heldout_rows = LabelledRows(store, heldout, classes);

  // Actions: clusters whose members carry a dominant label.
  const ActionSet set = ReadActions(ctx, options, store, classes);
  out["actions"] = set.rows;
  out["min_share"] = options.min_share;
  if (set.actions.size() < 2)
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
  const double heldout_accuracy =
      HeldoutAccuracy(fit.model, store, heldout, heldout_rows, window_length);
  out["classifier"] = ClassifierJson(
      co, classes, store, train_rows, heldout_rows, fit, heldout_accuracy);

  ScoreSequences(ctx,
                 options,
                 store,
                 set,
                 classes,
                 fit.model,
                 window_length,
                 device,
                 &out);
  return finish("");
}

}  // namespace comand::eval_torch
