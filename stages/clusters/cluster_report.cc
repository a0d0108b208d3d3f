#include "stages/clusters/cluster_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "stages/clusters/cluster_features.h"

namespace comand::clusters {
namespace {

Json NumberOrNull(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

std::string Fixed3(const Json& v) {
  if (v.is_null()) return "—";
  char b[16];
  std::snprintf(b, sizeof(b), "%.3f", v.get<double>());
  return b;
}

Json ClustersJson(const ClustersResult& r, int k) {
  Json clusters = Json::array();
  for (int c = 0; c < k; ++c) {
    Json row = {{"id", c},
                {"size", r.sizes[c]},
                {"name", r.names[c].name},
                {"top_words", r.names[c].top_words},
                {"mixed", r.names[c].mixed},
                {"outliers", r.outliers[c]}};
    if (!r.dominant_names[c].empty()) {
      row["dominant_label"] = r.dominant_names[c];
      row["label_share"] = r.dominant[c].share;
      row["label_mixed"] = r.dominant[c].mixed;
    }
    clusters.push_back(row);
  }
  return clusters;
}

// The cluster table of report.md.
void ClusterTable(const ClustersOptions& options,
                  const ClustersResult& r,
                  std::ostringstream* md) {
  bool labels = false;  // label columns when some cluster has a label
  for (const auto& n : r.dominant_names) labels = labels || !n.empty();
  const bool flagged = options.outliers != "none";
  *md << "| id | name | size | top words | mixed |"
      << (labels ? " dominant label | share |" : "")
      << (flagged ? " outliers |" : "") << "\n| --- | --- | --- | --- | --- |"
      << (labels ? " --- | --- |" : "") << (flagged ? " --- |" : "") << "\n";
  for (int c = 0; c < options.kmeans.k; ++c) {
    std::string words;
    for (const auto& wd : r.names[c].top_words)
      words += (words.empty() ? "" : ", ") + wd;
    *md << "| " << c << " | " << r.names[c].name << " | " << r.sizes[c] << " | "
        << words << " | " << (r.names[c].mixed ? "yes" : "") << " |";
    if (labels) {
      const bool has = !r.dominant_names[c].empty();
      char share[16];
      std::snprintf(share, sizeof(share), "%.0f%%", 100 * r.dominant[c].share);
      *md << " " << (has ? r.dominant_names[c] : "—") << " | "
          << (has ? share : "—") << " |";
    }
    if (flagged) *md << " " << r.outliers[c] << " |";
    *md << "\n";
  }
}

}  // namespace

Json AblationRow(const std::string& name,
                 const std::string& kind,
                 int64_t dims,
                 const std::string& fit,
                 const std::string& score,
                 const std::string& frequency,
                 const Scores& scores) {
  Json row = ScoresJson(scores);
  row["features"] = name;
  row["dims"] = dims;
  row["fit"] = fit;
  row["score"] = score;
  if (IsAfbFamily(kind)) row["frequency"] = frequency;
  return row;
}

Json ReportJson(const ClustersOptions& options, const ClustersResult& r) {
  int64_t flagged = 0;
  for (int64_t o : r.outliers) flagged += o;
  Json j = {{"k", options.kmeans.k},
            {"n_windows", r.n_windows},
            {"inertia", r.inertia},
            {"features", options.features},
            {"subset", r.subset},
            {"clusters", ClustersJson(r, options.kmeans.k)},
            {"ablation", r.ablation},
            {"fit", options.fit},
            {"score", options.score},
            {"frequency", options.frequency},
            {"seed", r.seed},
            {"outlier_rule", options.outliers},
            {"n_outliers", flagged},
            {"quality", r.quality_sets},
            {"name_quality", NumberOrNull(r.name_quality)}};
  if (options.outliers == "sigma") j["outlier_sigma"] = options.outlier_sigma;
  if (!std::isnan(r.quality.nmi)) {
    j["label"] = r.source == "synthetic" ? "action" : "content";
    j.update(ScoresJson(r.quality));
  }
  if (!std::isnan(r.verb_quality.nmi)) j["nmi_verb"] = r.verb_quality.nmi;
  return j;
}

std::string ReportMarkdown(const ClustersOptions& options,
                           const ClustersResult& r,
                           const Json& j) {
  const Json& ablation = j["ablation"];
  std::ostringstream md;
  md << "# Action clusters (k = " << options.kmeans.k << ", "
     << j["n_windows"].get<int64_t>() << " windows, " << options.features
     << ")\n\n";
  ClusterTable(options, r, &md);
  if (!ablation.empty()) {
    md << "\n## Ablation: clustering quality against the "
       << j.value("label", std::string("content")) << " label\n\n"
       << "Scored on " << options.score << " windows; fit: the windows "
       << "k-means was fitted on.\n\n"
       << "| features | dims | fit | NMI | ARI | purity |\n"
          "| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& a : ablation) {
      md << "| " << a["features"].get<std::string>() << " | "
         << a["dims"].get<int64_t>() << " | " << a["fit"].get<std::string>()
         << " | " << Fixed3(a["nmi"]) << " | " << Fixed3(a["ari"]) << " | "
         << Fixed3(a["purity"]) << " |\n";
    }
  }
  return md.str();
}

}  // namespace comand::clusters
