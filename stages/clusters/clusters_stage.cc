#include "stages/clusters/clusters_stage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <glog/logging.h>

#include "ik/analytic_ik.h"
#include "ik/bvh_export.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "stages/clusters/cluster_naming.h"
#include "stages/clusters/clusters_options.h"
#include "stages/ingest/motion_store.h"
#include "stages/kmeans/kmeans.h"
#include "stages/kmeans/label_metrics.h"
#include "stages/pae/pae_options.h"
#include "stages/tsne/scatter_plot.h"
#include "stages/tsne/tsne.h"
#include "stages/windows/windows.h"

namespace comand::clusters {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Latents {
  RowMatrixXf afb, phase;
  std::vector<int32_t> motion, centre;
};

Latents ReadLatents(const std::string& path) {
  Hdf5Reader r(path);
  Latents l;
  l.afb = r.ReadMatrixF32("/afb", -1);
  l.phase = r.ReadMatrixF32("/phase", l.afb.cols() / 3);
  l.motion = r.ReadI32("/window_motion", {l.afb.rows()});
  l.centre = r.ReadI32("/window_centre", {l.afb.rows()});
  return l;
}

// Per-dimension z-score (population std, floored).
void Standardise(RowMatrixXf* x) {
  const Eigen::RowVectorXd mean = x->cast<double>().colwise().mean();
  const Eigen::RowVectorXd var =
      (x->cast<double>().rowwise() - mean).array().square().colwise().mean();
  for (Eigen::Index c = 0; c < x->cols(); ++c) {
    const double s = std::max(std::sqrt(var[c]), 1e-12);
    x->col(c) = ((x->col(c).cast<double>().array() - mean[c]) / s)
                    .cast<float>()
                    .matrix();
  }
}

// The normalised 67-d window of latent window `w`, every `stride`-th frame.
RowMatrixXf RawWindows(const stages::MotionStore& store,
                       const Latents& l,
                       const std::vector<int64_t>& rows,
                       int tw,
                       int stride) {
  std::vector<const RowMatrixXf*> features;
  for (const auto& m : store.motions) features.push_back(&m.features);
  stages::WindowSet set;
  set.motion = l.motion;
  set.centre = l.centre;
  set.clamped.assign(l.motion.size(), 0);
  const std::vector<float> flat =
      stages::GatherWindows(features, store.mean, store.std, set, rows, tw);
  const int d = stages::kMotionFeatureDims, taps = (tw + stride - 1) / stride;
  RowMatrixXf out(rows.size(), d * taps);
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int c = 0; c < d; ++c) {
      for (int t = 0; t < taps; ++t)
        out(i, c * taps + t) = flat[(i * d + c) * tw + t * stride];
    }
  }
  return out;
}

// The feature matrix of one choice, before z-scoring.
RowMatrixXf Features(const std::string& kind,
                     const stages::MotionStore& store,
                     const Latents& l,
                     const std::vector<int64_t>& rows,
                     int tw) {
  const int64_t n = static_cast<int64_t>(rows.size()), c = l.phase.cols();
  if (kind == "afb" || kind == "afb_phase") {
    RowMatrixXf x(n, kind == "afb" ? 3 * c : 5 * c);
    for (int64_t i = 0; i < n; ++i) {
      x.row(i).head(3 * c) = l.afb.row(rows[i]);
      if (kind == "afb_phase") {
        for (int64_t j = 0; j < c; ++j) {
          x(i, 3 * c + j) =
              static_cast<float>(std::sin(kTwoPi * l.phase(rows[i], j)));
          x(i, 4 * c + j) =
              static_cast<float>(std::cos(kTwoPi * l.phase(rows[i], j)));
        }
      }
    }
    return x;
  }
  if (kind == "mean_std") {
    const RowMatrixXf raw = RawWindows(store, l, rows, tw, 1);
    const int d = stages::kMotionFeatureDims;
    RowMatrixXf x(n, 2 * d);
    for (int64_t i = 0; i < n; ++i) {
      for (int k = 0; k < d; ++k) {
        const Eigen::ArrayXf v =
            raw.row(i).segment(k * tw, tw).transpose().array();
        x(i, k) = v.mean();
        x(i, d + k) = std::sqrt((v - v.mean()).square().mean());
      }
    }
    return x;
  }
  // pca_raw: the raw window (every 4th frame, 67 x 11) projected on its top
  // 3C principal components, computed over the clustered windows.
  const RowMatrixXf raw = RawWindows(store, l, rows, tw, 4);
  const Eigen::RowVectorXd mean = raw.cast<double>().colwise().mean();
  const Eigen::MatrixXd centred = raw.cast<double>().rowwise() - mean;
  const Eigen::MatrixXd cov =
      centred.transpose() * centred / std::max<double>(1.0, n - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::MatrixXd basis =
      eig.eigenvectors().rightCols(3 * c).rowwise().reverse();
  return (centred * basis).cast<float>();
}

struct Scores {
  double nmi = NAN, ari = NAN, purity = NAN;
};

Scores Score(const std::vector<int32_t>& assignment,
             const std::vector<int32_t>& truth) {
  Scores s;
  bool any = false;
  for (int32_t t : truth) any = any || t >= 0;
  if (!any) return s;
  s.nmi = NormalizedMutualInfo(assignment, truth);
  s.ari = AdjustedRandIndex(assignment, truth);
  s.purity = Purity(assignment, truth);
  return s;
}

Json ScoresJson(const Scores& s) {
  auto v = [](double x) { return std::isnan(x) ? Json(nullptr) : Json(x); };
  return {{"nmi", v(s.nmi)}, {"ari", v(s.ari)}, {"purity", v(s.purity)}};
}

constexpr int kSamplesPerCluster = 3;

// For each cluster, the member windows nearest its centroid as joint
// positions: samples/cluster_<id>_<k>.npy, [Tw, 22, 3] f32 (the store's
// canonical joints around the window centre, edge frames repeated), and the
// same window as samples/cluster_<id>_<k>.bvh on the target skeleton: the
// analytic HumanML3D IK (ik/analytic_ik.h) is exact for the store's joints,
// which are on that skeleton.
void WriteSamples(const RunContext& ctx,
                  const stages::MotionStore& store,
                  const Latents& l,
                  const std::vector<int64_t>& rows,
                  const RowMatrixXf& x,
                  const KMeansResult& km,
                  const std::vector<ClusterName>& names,
                  int tw,
                  StageReport* report) {
  const std::filesystem::path dir = ctx.stage_dir / "samples";
  std::filesystem::create_directories(dir);
  Json index = Json::array();
  for (int c = 0; c < static_cast<int>(km.centroids.rows()); ++c) {
    std::vector<std::pair<float, int64_t>> members;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (km.assignment[i] == c)
        members.push_back(
            {(x.row(i) - km.centroids.row(c)).squaredNorm(), int64_t(i)});
    }
    std::sort(members.begin(), members.end());
    for (int s = 0;
         s < kSamplesPerCluster && s < static_cast<int>(members.size());
         ++s) {
      const int64_t w = rows[members[s].second];
      const RowMatrixXf& joints = store.motions[l.motion[w]].joints;
      RowMatrixXf window(tw, 66);
      for (int t = 0; t < tw; ++t) {
        const int64_t frame =
            std::clamp<int64_t>(l.centre[w] - tw / 2 + t, 0, joints.rows() - 1);
        window.row(t) = joints.row(frame);
      }
      char file[64];
      std::snprintf(file, sizeof(file), "cluster_%02d_%d.npy", c, s);
      WriteNpyF32((dir / file).string(), {tw, 22, 3}, window.data());
      report->outputs.push_back(std::string("samples/") + file);
      std::string bvh = file;
      bvh.replace(bvh.size() - 4, 4, ".bvh");
      ik::WriteFitBvh((dir / bvh).string(),
                      ik::AnalyticIk(window.cast<double>()));
      report->outputs.push_back("samples/" + bvh);
      index.push_back({{"file", std::string("samples/") + file},
                       {"bvh", "samples/" + bvh},
                       {"cluster", c},
                       {"name", names[c].name},
                       {"motion", store.motions[l.motion[w]].name},
                       {"centre", l.centre[w]}});
    }
  }
  WriteJson((dir / "index.json").string(), index);
  report->outputs.push_back("samples/index.json");
}

// One run of the stage under its options.
class ClustersRun {
 public:
  explicit ClustersRun(const Config& config)
      : options_(ReadClustersOptions(config.Section("clusters"))),
        seed_(config.global().seed),
        threads_(config.global().threads),
        window_length_(static_cast<int>(
            stages::ReadPaeOptions(config.Section("pae")).window_length)) {}
  StageReport Run(const RunContext& ctx);
  // k-means, the ablation's raw windows and t-SNE over every latent window
  // (memory::ClustersBytes + memory::TsneBytes; the subset only shrinks it).
  int64_t EstimateMemoryBytes(const RunContext& ctx) const {
    const std::string latents =
        (ctx.InputDir("latents") / "latents.h5").string();
    const std::vector<int64_t> shape = memory::DatasetShape(latents, "/afb");
    if (shape.size() != 2) return 0;  // unreadable: the stage reports it
    const int64_t n = shape[0], afb_cols = shape[1];
    const int64_t d =
        options_.features == "afb_phase" ? afb_cols / 3 * 5 : afb_cols;
    const bool raw = options_.ablation || options_.features == "mean_std" ||
                     options_.features == "pca_raw";
    const int64_t frames =
        memory::StoreFrames((ctx.InputDir("ingest") / "motions.h5").string());
    return memory::ClustersBytes(
               frames, n, d, options_.kmeans.k, window_length_, raw) +
           memory::TsneBytes(
               n, options_.perplexity, tsne::TsneOptions().exact_below);
  }

 private:
  KMeansResult Cluster(const RowMatrixXf& x) const {
    KMeansOptions o = options_.kmeans;
    o.seed = seed_;
    o.threads = threads_;
    return KMeans(x, o);
  }

  ClustersOptions options_;
  uint64_t seed_;
  int threads_;
  int window_length_;
};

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

// The labels and captions of each clustered window.
struct WindowLabels {
  std::vector<int32_t> content, verb;
  std::vector<const std::vector<std::string>*> captions;  // into MotionTokens
};

// Labels of latent rows `rows`; captions point into `motion_tokens`.
WindowLabels LabelWindows(
    const stages::MotionStore& store,
    const Latents& l,
    const std::vector<int64_t>& rows,
    const std::vector<std::vector<std::string>>& motion_tokens) {
  const int64_t n = static_cast<int64_t>(rows.size());
  WindowLabels w;
  w.content.resize(n);
  w.verb.resize(n);
  w.captions.resize(n);
  for (int64_t i = 0; i < n; ++i) {
    const auto& m = store.motions[l.motion[rows[i]]];
    w.content[i] = m.content;
    w.verb[i] = m.verb;
    w.captions[i] = &motion_tokens[l.motion[rows[i]]];
  }
  return w;
}

// The ablation rows: the clustering quality of each feature kind, `quality`
// for the configured one, `cluster` (k-means) for the others.
template <typename ClusterFn>
Json AblationRows(const ClustersOptions& options,
                  const Scores& quality,
                  const stages::MotionStore& store,
                  const Latents& l,
                  const std::vector<int64_t>& rows,
                  int window_length,
                  const std::vector<int32_t>& content,
                  const ClusterFn& cluster) {
  Json ablation = Json::array();
  if (!options.ablation) return ablation;
  for (const char* kind : {"afb", "afb_phase", "pca_raw", "mean_std"}) {
    Scores s = quality;
    if (kind != options.features) {
      RowMatrixXf f = Features(kind, store, l, rows, window_length);
      Standardise(&f);
      s = Score(cluster(f).assignment, content);
    }
    Json row = ScoresJson(s);
    row["features"] = kind;
    ablation.push_back(row);
  }
  return ablation;
}

// t-SNE of the features and its plots (by cluster, by content label).
RowMatrixXf WriteTsne(const RunContext& ctx,
                      const ClustersOptions& options,
                      uint64_t seed,
                      int threads,
                      const RowMatrixXf& x,
                      const KMeansResult& km,
                      const std::vector<ClusterName>& names,
                      const stages::MotionStore& store,
                      const std::vector<int32_t>& content,
                      StageReport* report) {
  const int64_t n = x.rows();
  tsne::TsneOptions t;
  t.perplexity = std::min(options.perplexity, (n - 1) / 3.0);
  t.iterations = options.tsne_iterations;
  t.seed = seed;
  t.threads = threads;
  const RowMatrixXf xy = tsne::Tsne(x, t);
  std::vector<int> group(km.assignment.begin(), km.assignment.end());
  std::vector<std::string> legend;
  for (int c = 0; c < options.kmeans.k; ++c)
    legend.push_back(std::to_string(c) + " " + names[c].name);
  tsne::WriteScatterPng((ctx.stage_dir / "tsne.png").string(),
                        xy,
                        group,
                        legend,
                        "t-SNE of " + options.features +
                            " latents, coloured by cluster (k = " +
                            std::to_string(options.kmeans.k) + ")");
  if (!store.content_names.empty()) {
    std::vector<int> label_group(content.begin(), content.end());
    tsne::WriteScatterPng(
        (ctx.stage_dir / "tsne_labels.png").string(),
        xy,
        label_group,
        store.content_names,
        "t-SNE of " + options.features + " latents, coloured by content label");
    report->outputs.push_back("tsne_labels.png");
  }
  return xy;
}

// clusters.h5: the assignment, features, centroids, latent rows and t-SNE.
void WriteClustersH5(const RunContext& ctx,
                     const KMeansResult& km,
                     const RowMatrixXf& x,
                     const std::vector<int64_t>& rows,
                     const RowMatrixXf& xy) {
  Hdf5Writer w((ctx.stage_dir / "clusters.h5").string());
  w.WriteVector("/assignment", km.assignment);
  w.WriteMatrix("/features", x);
  w.WriteMatrix("/centroids", km.centroids);
  std::vector<int32_t> window_index(rows.begin(), rows.end());
  w.WriteVector("/window_index", window_index);
  w.WriteMatrix("/tsne", xy);
  w.Commit();
}

// Members of each of the k clusters.
std::vector<int64_t> ClusterSizes(const std::vector<int32_t>& assignment,
                                  int k) {
  std::vector<int64_t> sizes(k, 0);
  for (int32_t a : assignment) ++sizes[a];
  return sizes;
}

// report.json: the clusters, their names and the clustering quality.
Json ReportJson(const ClustersOptions& options,
                const std::string& subset,
                const KMeansResult& km,
                const std::vector<ClusterName>& names,
                const std::vector<int64_t>& sizes,
                const Json& ablation,
                const Scores& quality,
                const Scores& verb_quality,
                const std::string& source) {
  Json clusters = Json::array();
  for (int c = 0; c < options.kmeans.k; ++c) {
    clusters.push_back({{"id", c},
                        {"size", sizes[c]},
                        {"name", names[c].name},
                        {"top_words", names[c].top_words},
                        {"mixed", names[c].mixed}});
  }
  Json j = {{"k", options.kmeans.k},
            {"n_windows", int64_t(km.assignment.size())},
            {"inertia", km.inertia},
            {"features", options.features},
            {"subset", subset},
            {"clusters", clusters},
            {"ablation", ablation}};
  if (!std::isnan(quality.nmi)) {
    j["label"] = source == "synthetic" ? "action" : "content";
    j.update(ScoresJson(quality));
  }
  if (!std::isnan(verb_quality.nmi)) j["nmi_verb"] = verb_quality.nmi;
  return j;
}

// report.md (Table 1): the clusters and the ablation, from report.json `j`.
std::string ReportMarkdown(const ClustersOptions& options,
                           const std::vector<ClusterName>& names,
                           const std::vector<int64_t>& sizes,
                           const Json& j) {
  const Json& ablation = j["ablation"];
  std::ostringstream md;
  md << "# Action clusters (k = " << options.kmeans.k << ", "
     << j["n_windows"].get<int64_t>() << " windows, " << options.features
     << ")\n\n"
     << "| id | name | size | top words | mixed |\n| --- | --- | --- | --- | "
        "--- |\n";
  for (int c = 0; c < options.kmeans.k; ++c) {
    std::string words;
    for (const auto& wd : names[c].top_words)
      words += (words.empty() ? "" : ", ") + wd;
    md << "| " << c << " | " << names[c].name << " | " << sizes[c] << " | "
       << words << " | " << (names[c].mixed ? "yes" : "") << " |\n";
  }
  if (!ablation.empty()) {
    md << "\n## Ablation: clustering quality against the "
       << j.value("label", std::string("content"))
       << " label\n\n| features | NMI | ARI | purity |\n| --- | --- | --- | "
          "--- |\n";
    for (const auto& a : ablation) {
      auto f = [](const Json& v) {
        if (v.is_null()) return std::string("—");
        char b[16];
        std::snprintf(b, sizeof(b), "%.3f", v.get<double>());
        return std::string(b);
      };
      md << "| " << a["features"].get<std::string>() << " | " << f(a["nmi"])
         << " | " << f(a["ari"]) << " | " << f(a["purity"]) << " |\n";
    }
  }
  return md.str();
}

StageReport ClustersRun::Run(const RunContext& ctx) {
  const stages::MotionStore store =
      stages::ReadMotionStore((ctx.InputDir("ingest") / "motions.h5").string());
  const std::string latents_path =
      (ctx.InputDir("latents") / "latents.h5").string();
  const Latents l = ReadLatents(latents_path);
  const std::string subset =
      options_.subset != "auto"
          ? options_.subset
          : (store.source == "humanml3d" ? "paper_2to4s" : "all");
  const std::vector<int64_t> rows = SubsetRows(store, l, subset);
  if (static_cast<int64_t>(rows.size()) <= options_.kmeans.k) {
    throw InputError(latents_path,
                     "clusters.k",
                     std::to_string(rows.size()) + " windows for k = " +
                         std::to_string(options_.kmeans.k));
  }
  const int64_t n = static_cast<int64_t>(rows.size());
  const std::vector<std::vector<std::string>> motion_tokens =
      MotionTokens(store);
  const WindowLabels labels = LabelWindows(store, l, rows, motion_tokens);

  RowMatrixXf x = Features(options_.features, store, l, rows, window_length_);
  Standardise(&x);
  LOG(INFO) << "clusters: k-means k=" << options_.kmeans.k << " on " << n
            << " windows x " << x.cols() << " (" << options_.features
            << ", subset " << subset << ")";
  const KMeansResult km = Cluster(x);
  const std::vector<ClusterName> names =
      NameClusters(km.assignment, options_.kmeans.k, labels.captions);
  const Scores quality = Score(km.assignment, labels.content);
  const Scores verb_quality = Score(km.assignment, labels.verb);
  const Json ablation =
      AblationRows(options_,
                   quality,
                   store,
                   l,
                   rows,
                   window_length_,
                   labels.content,
                   [this](const RowMatrixXf& f) { return Cluster(f); });

  StageReport report;
  report.outputs = {"clusters.h5", "report.json", "report.md", "tsne.png"};
  const RowMatrixXf xy = WriteTsne(ctx,
                                   options_,
                                   seed_,
                                   threads_,
                                   x,
                                   km,
                                   names,
                                   store,
                                   labels.content,
                                   &report);
  WriteSamples(ctx, store, l, rows, x, km, names, window_length_, &report);
  WriteClustersH5(ctx, km, x, rows, xy);

  const std::vector<int64_t> sizes =
      ClusterSizes(km.assignment, options_.kmeans.k);
  const Json j = ReportJson(options_,
                            subset,
                            km,
                            names,
                            sizes,
                            ablation,
                            quality,
                            verb_quality,
                            store.source);
  WriteJson((ctx.stage_dir / "report.json").string(), j);
  WriteFileAtomic((ctx.stage_dir / "report.md").string(),
                  ReportMarkdown(options_, names, sizes, j));

  report.num_items = n;
  report.summary = {
      {"k", options_.kmeans.k}, {"n_windows", n}, {"inertia", km.inertia}};
  report.summary.update(ScoresJson(quality));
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
