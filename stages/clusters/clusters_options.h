#pragma once
// Options of the clusters stage (config section `clusters`, models.md §6):
// the k-means keys (k, n_init, max_iter, tol; stages/kmeans/kmeans.h) and
// the stage's own. The defaults reproduce the paper's setting: k-means on
// [A, F, B] of every clustered window, scored on all of them, no outliers.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"
#include "stages/kmeans/kmeans.h"

namespace comand::clusters {

struct ClustersOptions {
  KMeansOptions kmeans;  // clusters.k, n_init, max_iter, tol (threads from
                         // the run; seed from `seed` below)
  std::string features = "afb";   // afb | afb_speed | afb_phase | pca_raw |
                                  // mean_std | mean_std_pca: what is
                                  // clustered (cluster_features.h)
  std::string frequency = "raw";  // raw | log: F or ln F in the afb family
  std::string subset =
      "auto";  // auto | all | paper_2to4s (motions of 2-4 s; auto = by source)
  std::string fit = "all";    // all | train: the windows k-means is fitted on
  std::string score = "all";  // all | test: the windows the figures cover
  uint64_t seed = 0;          // k-means and t-SNE seed; 0 = the run's `seed`
  std::string outliers = "none";  // none | sigma: flag far members
  double outlier_sigma = 3.0;     // sigma: d > mean(d) + outlier_sigma std(d)
  bool ablation = true;           // also score the other feature choices
  double perplexity = 30;         // t-SNE perplexity
  int tsne_iterations = 1000;     // t-SNE gradient steps
  // Throws InputError naming the config line and `clusters.<key>`.
  void Check(const ConfigNode& node) const;
  // The resolved options that determine the outputs (the stage's params).
  Json ToJson() const;
};
ClustersOptions ReadClustersOptions(const ConfigNode& node);
// The fields of the `clusters` section (the k-means keys first).
const OptionList<ClustersOptions>& ClustersOptionFields();
std::vector<OptionDoc> ClustersOptionDocs();

}  // namespace comand::clusters
