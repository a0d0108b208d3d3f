#pragma once
// clusters/report.json and clusters/report.md (their keys are listed in
// clusters_stage.h) from what the stage computed.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/json_io.h"
#include "stages/clusters/cluster_naming.h"
#include "stages/clusters/cluster_quality.h"
#include "stages/clusters/clusters_options.h"

namespace comand::clusters {

// Everything the reports show of one run of the stage.
struct ClustersResult {
  std::string subset;  // the resolved clusters.subset
  std::string source;  // the store's source (synthetic | bvh | humanml3d)
  int64_t n_windows = 0;
  double inertia = 0;                       // over every clustered window
  uint64_t seed = 0;                        // the seed k-means and t-SNE used
  std::vector<ClusterName> names;           // [k], from the inliers' captions
  std::vector<int64_t> sizes;               // [k] members, outliers included
  std::vector<int64_t> outliers;            // [k] flagged members
  std::vector<DominantLabel> dominant;      // [k] over the inliers
  std::vector<std::string> dominant_names;  // [k] label names ("" none)
  std::vector<std::string> verbs;           // [k] dominant labels' verbs
  Scores quality;       // the configured score set (clusters.score)
  Scores verb_quality;  // the same windows against the verb label
  Json quality_sets;    // {"all": scores, "test": ..., "all_inliers": ...}
  Json ablation = Json::array();
  double name_quality = NAN;
  int64_t name_matches = 0, named_with_verb = 0;
};

// report.json: the keys of today's report (k, n_windows, inertia, features,
// subset, clusters[], ablation[], label, nmi, ari, purity, nmi_verb) plus
// fit, score, frequency, seed, outlier_rule, quality, name_quality and, per
// cluster, outliers and the dominant label.
Json ReportJson(const ClustersOptions& options, const ClustersResult& r);

// report.md: the cluster table (id, name, size, top words, mixed, plus the
// dominant label where labels exist and outliers when they are flagged) and
// the ablation table, from report.json `j`.
std::string ReportMarkdown(const ClustersOptions& options,
                           const ClustersResult& r,
                           const Json& j);

// The ablation row of one feature choice: features, dims, fit, score,
// frequency (afb family) and the scores.
Json AblationRow(const std::string& name,
                 const std::string& kind,
                 int64_t dims,
                 const std::string& fit,
                 const std::string& score,
                 const std::string& frequency,
                 const Scores& scores);

}  // namespace comand::clusters
