#pragma once
// Options of the clusters stage (config section `clusters`, models.md §6):
// the k-means keys (k, n_init, max_iter, tol; stages/kmeans/kmeans.h) and
// the stage's own.

#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"
#include "stages/kmeans/kmeans.h"

namespace comand::clusters {

struct ClustersOptions {
  KMeansOptions kmeans;  // clusters.k, n_init, max_iter, tol (seed and threads
                         // from the run)
  std::string features =
      "afb";  // afb | afb_phase | pca_raw | mean_std: what is clustered
  std::string subset =
      "auto";  // auto | all | paper_2to4s (motions of 2-4 s; auto = by source)
  bool ablation = true;        // also score the other feature choices
  double perplexity = 30;      // t-SNE perplexity
  int tsne_iterations = 1000;  // t-SNE gradient steps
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
