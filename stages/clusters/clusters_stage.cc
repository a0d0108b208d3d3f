#include "stages/clusters/clusters_stage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/clusters/cluster_features.h"
#include "stages/clusters/cluster_files.h"
#include "stages/clusters/cluster_fit.h"
#include "stages/clusters/cluster_naming.h"
#include "stages/clusters/cluster_outputs.h"
#include "stages/clusters/cluster_quality.h"
#include "stages/clusters/cluster_report.h"
#include "stages/clusters/clusters_options.h"
#include "stages/clusters/outliers.h"
#include "stages/ingest/motion_store.h"
#include "stages/pae/pae_options.h"
#include "stages/tsne/tsne.h"
#include "stages/windows/windows.h"

namespace comand::clusters {
namespace {

// The rows of `l` that subset `subset` keeps: all, or the 2–4 s motions.
std::vector<int64_t> SubsetRows(const stages::MotionStore& store,
                                const Latents& l,
                                const std::string& subset) {
  std::vector<int64_t> rows;
  for (int64_t i = 0; i < l.afb.rows(); ++i) {
    const int64_t frames = store.motions[l.motion[i]].features.rows();
    if (subset == "all" || (frames >= 40 && frames <= 80)) rows.push_back(i);
  }
  return rows;
}

// The caption tokens of each motion of `store`.
std::vector<std::vector<std::string>> MotionTokens(
    const stages::MotionStore& store) {
  std::vector<std::vector<std::string>> motion_tokens(store.motions.size());
  for (size_t m = 0; m < store.motions.size(); ++m) {
    for (const auto& c : store.motions[m].captions)
      motion_tokens[m].push_back(c.tokens);
  }
  return motion_tokens;
}

// What the stage reads, and the clustered windows' labels and sets.
struct Inputs {
  stages::MotionStore store;
  Latents latents;
  std::string subset;              // resolved
  std::vector<int64_t> rows;       // [n] clustered latent rows
  std::vector<uint8_t> fit, test;  // [n] k-means fit set; test-split windows
  std::vector<uint8_t> score;      // [n] the scored set; empty = all
  std::vector<int32_t> content, verb;  // [n] labels, -1 none
  std::vector<std::vector<std::string>> motion_tokens;
  std::vector<const std::vector<std::string>*> captions;  // [n]
};

// [n] flags: the windows of motions of `split`.
std::vector<uint8_t> SplitMask(const Inputs& in, stages::Split split) {
  std::vector<uint8_t> mask(in.rows.size(), 0);
  for (size_t i = 0; i < in.rows.size(); ++i)
    mask[i] = in.store.motions[in.latents.motion[in.rows[i]]].split == split;
  return mask;
}

// Labels, captions and window sets of the clustered rows; a fit or score
// set too small for the options is an error naming `config` and the key.
void LabelRows(const ClustersOptions& o,
               const std::string& config,
               Inputs* in) {
  const size_t n = in->rows.size();
  in->motion_tokens = MotionTokens(in->store);
  for (size_t i = 0; i < n; ++i) {
    const int32_t m = in->latents.motion[in->rows[i]];
    in->content.push_back(in->store.motions[m].content);
    in->verb.push_back(in->store.motions[m].verb);
    in->captions.push_back(&in->motion_tokens[m]);
  }
  in->test = SplitMask(*in, stages::Split::kTest);
  in->fit = o.fit == "train" ? SplitMask(*in, stages::Split::kTrain)
                             : std::vector<uint8_t>(n, 1);
  const auto count = [](const std::vector<uint8_t>& v) {
    return std::count(v.begin(), v.end(), uint8_t{1});
  };
  if (count(in->fit) <= o.kmeans.k) {
    throw InputError(config,
                     "clusters.fit",
                     "train: " + std::to_string(count(in->fit)) + " of the " +
                         std::to_string(n) +
                         " clustered windows belong to train-split motions, "
                         "too few for k = " +
                         std::to_string(o.kmeans.k));
  }
  if (o.score == "test") {
    if (count(in->test) == 0) {
      throw InputError(config,
                       "clusters.score",
                       "test: none of the " + std::to_string(n) +
                           " clustered windows belongs to a test-split motion");
    }
    in->score = in->test;
  }
}

Inputs ReadInputs(const RunContext& ctx,
                  const ClustersOptions& o,
                  const std::string& config) {
  Inputs in;
  in.store =
      stages::ReadMotionStore((ctx.InputDir("ingest") / "motions.h5").string());
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  in.latents = ReadLatents(latents_path);
  in.subset = o.subset != "auto"
                  ? o.subset
                  : (in.store.source == "humanml3d" ? "paper_2to4s" : "all");
  in.rows = SubsetRows(in.store, in.latents, in.subset);
  if (static_cast<int64_t>(in.rows.size()) <= o.kmeans.k) {
    throw InputError(latents_path,
                     "clusters.k",
                     std::to_string(in.rows.size()) +
                         " windows for k = " + std::to_string(o.kmeans.k));
  }
  LabelRows(o, config, &in);
  return in;
}

// One clustering: the z-scored features and k-means on them.
struct Clustering {
  RowMatrixXf x;
  KMeansResult km;
};

// Per window the distance to its centroid and the outlier flags.
struct Members {
  std::vector<double> distance;          // [n]
  std::vector<uint8_t> outlier, inlier;  // [n]
};

// One run of the stage under its options.
class ClustersRun {
 public:
  explicit ClustersRun(const Config& config)
      : options_(ReadClustersOptions(config.Section("clusters"))),
        config_path_(config.path()),
        seed_(options_.seed != 0 ? options_.seed : config.global().seed),
        threads_(config.global().threads),
        window_length_(static_cast<int>(
            stages::ReadPaeOptions(config.Section("pae")).window_length)) {}
  StageReport Run(const RunContext& ctx);
  int64_t EstimateMemoryBytes(const RunContext& ctx) const;

 private:
  Clustering Cluster(FeatureBuilder* features,
                     const std::string& kind,
                     const std::string& frequency,
                     const std::vector<uint8_t>& fit) const {
    Clustering c;
    c.x = features->Build(kind, frequency);
    Standardise(&c.x, fit);
    KMeansOptions o = options_.kmeans;
    o.seed = seed_;
    o.threads = threads_;
    c.km = FitClusters(c.x, fit, o);
    return c;
  }
  Json Ablation(FeatureBuilder* features,
                const Inputs& in,
                const Scores& configured) const;
  Members FlagMembers(const Clustering& c) const;
  ClustersResult Summarise(const Inputs& in,
                           const Clustering& c,
                           const Members& m) const;
  void WriteLabelFiles(const RunContext& ctx,
                       const Inputs& in,
                       const Clustering& c,
                       const Members& m,
                       const ClustersResult& r,
                       const std::vector<std::string>& pictures) const;

  ClustersOptions options_;
  std::string config_path_;  // for messages
  uint64_t seed_;            // clusters.seed, or the run's seed when that is 0
  int threads_;
  int window_length_;
};

// k-means, the raw windows shared by the ablation's pca_raw and mean_std
// kinds, their PCA, and t-SNE over every latent window (the subset only
// shrinks it).
int64_t ClustersRun::EstimateMemoryBytes(const RunContext& ctx) const {
  const std::string latents = (ctx.InputDir("latents") / "latents.h5").string();
  const std::vector<int64_t> shape = memory::DatasetShape(latents, "/afb");
  if (shape.size() != 2) return 0;  // unreadable: the stage reports it
  const int64_t n = shape[0], channels = shape[1] / 3;
  const std::string& kind = options_.features;
  const int64_t d = FeatureDims(kind, channels);
  const bool raw = options_.ablation || !IsAfbFamily(kind);
  const bool pca_raw = options_.ablation || kind == "pca_raw";
  const int64_t frames =
      memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
  return memory::ClustersBytes(
             frames, n, d, options_.kmeans.k, window_length_, raw) +
         (pca_raw ? memory::ClustersPcaBytes(
                        int64_t{stages::kMotionFeatureDims} * window_length_)
                  : 0) +
         memory::TsneBytes(
             n, options_.perplexity, tsne::TsneOptions().exact_below);
}

// The ablation rows: the configured kind reuses `configured`; every other
// kind is clustered and scored the same way; afb_paper is afb as the paper
// ran it (raw F, fitted on every window) when that differs.
Json ClustersRun::Ablation(FeatureBuilder* features,
                           const Inputs& in,
                           const Scores& configured) const {
  Json rows = Json::array();
  if (!options_.ablation) return rows;
  const int64_t channels = in.latents.phase.cols();
  for (const std::string& kind : FeatureKinds()) {
    Scores s = configured;
    if (kind != options_.features) {
      const Clustering c = Cluster(features, kind, options_.frequency, in.fit);
      s = ScoreWindows(c.km.assignment, in.content, in.score);
    }
    rows.push_back(AblationRow(kind,
                               kind,
                               FeatureDims(kind, channels),
                               options_.fit,
                               options_.score,
                               options_.frequency,
                               s));
  }
  if (options_.frequency != "raw" || options_.fit != "all") {
    const std::vector<uint8_t> all(in.rows.size(), 1);
    const Clustering c = Cluster(features, "afb", "raw", all);
    rows.push_back(
        AblationRow("afb_paper",
                    "afb",
                    FeatureDims("afb", channels),
                    "all",
                    options_.score,
                    "raw",
                    ScoreWindows(c.km.assignment, in.content, in.score)));
  }
  return rows;
}

Members ClustersRun::FlagMembers(const Clustering& c) const {
  Members m;
  m.distance = CentroidDistances(c.x, c.km.centroids, c.km.assignment);
  m.outlier = options_.outliers == "sigma"
                  ? SigmaOutliers(c.km.assignment,
                                  m.distance,
                                  options_.kmeans.k,
                                  options_.outlier_sigma)
                  : std::vector<uint8_t>(m.distance.size(), 0);
  m.inlier.resize(m.outlier.size());
  for (size_t i = 0; i < m.outlier.size(); ++i) m.inlier[i] = !m.outlier[i];
  return m;
}

// `keep` restricted to the inliers (keep empty: all windows).
std::vector<uint8_t> InliersOf(const std::vector<uint8_t>& keep,
                               const std::vector<uint8_t>& inlier) {
  std::vector<uint8_t> out(inlier);
  for (size_t i = 0; i < out.size() && !keep.empty(); ++i)
    out[i] = out[i] && keep[i];
  return out;
}

// quality: {"all", "test" (with test windows), and with outliers flagged
// "all_inliers", "test_inliers"}.
Json QualitySets(const ClustersOptions& o,
                 const Inputs& in,
                 const std::vector<int32_t>& assignment,
                 const Members& m) {
  const bool has_test =
      std::any_of(in.test.begin(), in.test.end(), [](uint8_t t) { return t; });
  Json q = {{"all", ScoresJson(ScoreWindows(assignment, in.content, {}))}};
  if (has_test)
    q["test"] = ScoresJson(ScoreWindows(assignment, in.content, in.test));
  if (o.outliers == "none") return q;
  q["all_inliers"] = ScoresJson(ScoreWindows(assignment, in.content, m.inlier));
  if (has_test) {
    q["test_inliers"] = ScoresJson(
        ScoreWindows(assignment, in.content, InliersOf(in.test, m.inlier)));
  }
  return q;
}

// Cluster names from the inliers' captions.
std::vector<ClusterName> NameInliers(const Inputs& in,
                                     const std::vector<int32_t>& assignment,
                                     const std::vector<uint8_t>& inlier,
                                     int k) {
  if (std::all_of(inlier.begin(), inlier.end(), [](uint8_t i) { return i; }))
    return NameClusters(assignment, k, in.captions);
  std::vector<int32_t> a;
  std::vector<const std::vector<std::string>*> captions;
  for (size_t i = 0; i < assignment.size(); ++i) {
    if (!inlier[i]) continue;
    a.push_back(assignment[i]);
    captions.push_back(in.captions[i]);
  }
  return NameClusters(a, k, captions);
}

ClustersResult ClustersRun::Summarise(const Inputs& in,
                                      const Clustering& c,
                                      const Members& m) const {
  const int k = options_.kmeans.k;
  const std::vector<int32_t>& a = c.km.assignment;
  ClustersResult r;
  r.subset = in.subset;
  r.source = in.store.source;
  r.n_windows = static_cast<int64_t>(a.size());
  r.inertia = c.km.inertia;
  r.seed = seed_;
  r.names = NameInliers(in, a, m.inlier, k);
  r.sizes.assign(k, 0);
  for (int32_t id : a) ++r.sizes[id];
  r.outliers = OutliersPerCluster(a, m.outlier, k);
  r.dominant = DominantLabels(a, in.content, m.inlier, k);
  r.dominant_names.resize(k);
  for (int i = 0; i < k; ++i) {
    const int32_t l = r.dominant[i].label;
    if (l >= 0 && l < static_cast<int32_t>(in.store.content_names.size()))
      r.dominant_names[i] = in.store.content_names[l];
  }
  r.verbs = DominantVerbs(a,
                          in.content,
                          in.verb,
                          m.inlier,
                          r.dominant,
                          in.store.content_names,
                          in.store.verb_names);
  std::vector<std::string> names;
  for (const ClusterName& n : r.names) names.push_back(n.name);
  const NameQuality nq = ScoreNames(names, r.verbs);
  r.name_quality = nq.share;
  r.name_matches = nq.matched;
  r.named_with_verb = nq.with_verb;
  r.quality = ScoreWindows(a, in.content, in.score);
  r.verb_quality = ScoreWindows(a, in.verb, in.score);
  r.quality_sets = QualitySets(options_, in, a, m);
  return r;
}

// The label-file rows of the clustered windows, in latent order.
std::vector<WindowRow> WindowRows(const Inputs& in,
                                  const Clustering& c,
                                  const Members& m) {
  // Window j of each latent row: its rank within its motion.
  std::vector<int64_t> window(in.latents.motion.size());
  std::vector<int64_t> seen(in.store.motions.size(), 0);
  for (size_t i = 0; i < window.size(); ++i)
    window[i] = seen[in.latents.motion[i]]++;
  std::vector<WindowRow> rows;
  for (size_t i = 0; i < in.rows.size(); ++i) {
    const int64_t w = in.rows[i];
    const int32_t motion = in.latents.motion[w];
    const auto& record = in.store.motions[motion];
    rows.push_back({motion,
                    record.name,
                    static_cast<int64_t>(record.features.rows()),
                    window[w],
                    c.km.assignment[i],
                    m.distance[i],
                    m.outlier[i] != 0});
  }
  return rows;
}

// labels.tsv, motions.tsv and table1.md.
void ClustersRun::WriteLabelFiles(
    const RunContext& ctx,
    const Inputs& in,
    const Clustering& c,
    const Members& m,
    const ClustersResult& r,
    const std::vector<std::string>& pictures) const {
  const std::vector<WindowRow> rows = WindowRows(in, c, m);
  std::vector<std::string> names;
  for (const ClusterName& n : r.names) names.push_back(n.name);
  WriteFileAtomic((ctx.stage_dir / "labels.tsv").string(),
                  LabelsTsv(rows, names));
  WriteFileAtomic((ctx.stage_dir / "motions.tsv").string(),
                  MotionsTsv(rows, names));
  std::vector<Table1Row> table;
  for (int id = 0; id < options_.kmeans.k; ++id) {
    table.push_back({id,
                     names[id],
                     r.dominant[id].inliers,
                     r.outliers[id],
                     r.dominant_names[id],
                     r.dominant[id].share,
                     r.dominant[id].mixed,
                     pictures[id]});
  }
  const std::string title =
      "Table 1: action clusters (k = " + std::to_string(options_.kmeans.k) +
      ", " + std::to_string(rows.size()) + " windows, " + options_.features +
      ")";
  WriteFileAtomic(
      (ctx.stage_dir / "table1.md").string(),
      Table1Markdown(
          title, table, r.name_quality, r.name_matches, r.named_with_verb));
}

StageReport ClustersRun::Run(const RunContext& ctx) {
  const Inputs in = ReadInputs(ctx, options_, config_path_);
  FeatureBuilder features(
      in.store, in.latents, in.rows, in.fit, window_length_);
  const Clustering c =
      Cluster(&features, options_.features, options_.frequency, in.fit);
  LOG(INFO) << "clusters: k-means k=" << options_.kmeans.k << " on "
            << in.rows.size() << " windows x " << c.x.cols() << " ("
            << options_.features << ", subset " << in.subset << ", fit "
            << options_.fit << ")";
  const Members m = FlagMembers(c);
  ClustersResult r = Summarise(in, c, m);
  r.ablation = Ablation(&features, in, r.quality);

  StageReport report;
  report.outputs = {"clusters.h5",
                    "report.json",
                    "report.md",
                    "labels.tsv",
                    "motions.tsv",
                    "table1.md"};
  const ClusteredWindows w{
      &in.store, &in.latents, &in.rows, &c.x, window_length_};
  const RowMatrixXf xy = WriteTsne(
      ctx, options_, seed_, threads_, w, c.km, r.names, in.content, &report);
  WriteSamples(ctx, w, c.km, r.names, &report);
  const std::vector<std::string> pictures =
      WritePictures(ctx, w, c.km, m.inlier, r.names, &report);
  WriteClustersH5(ctx, w, c.km, xy);
  WriteLabelFiles(ctx, in, c, m, r, pictures);
  const Json j = ReportJson(options_, r);
  WriteJson((ctx.stage_dir / "report.json").string(), j);
  WriteFileAtomic((ctx.stage_dir / "report.md").string(),
                  ReportMarkdown(options_, r, j));

  report.num_items = r.n_windows;
  report.summary = {{"k", options_.kmeans.k},
                    {"n_windows", r.n_windows},
                    {"inertia", r.inertia},
                    {"name_quality", j["name_quality"]},
                    {"n_outliers", j["n_outliers"]}};
  report.summary.update(ScoresJson(r.quality));
  return report;
}

}  // namespace

}  // namespace comand::clusters

namespace comand::stage::clusters {

namespace {

Json Params(const Config& c) {
  return ::comand::clusters::ReadClustersOptions(c.Section("clusters"))
      .ToJson();
}

int64_t Memory(const RunContext& ctx) {
  return ::comand::clusters::ClustersRun(*ctx.config).EstimateMemoryBytes(ctx);
}

}  // namespace

StageSpec Spec() {
  return {"clusters",
          {"ingest", "latents"},
          Params,
          Memory,
          nullptr,
          ::comand::clusters::ClustersOptionDocs};
}

StageReport Run(const RunContext& ctx) {
  return ::comand::clusters::ClustersRun(*ctx.config).Run(ctx);
}

}  // namespace comand::stage::clusters
