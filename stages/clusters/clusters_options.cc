#include "stages/clusters/clusters_options.h"

namespace comand::clusters {
namespace {

// The keys added after the params JSON was fixed enter it only when they
// differ from their defaults, so that a config that leaves them out keeps
// its parameter hash (tests/stages/stage_options_test.cc); outlier_sigma
// matters only with outliers: sigma.
void AddNonDefaultParams(const ClustersOptions& o, Json* params) {
  const ClustersOptions d;
  if (o.frequency != d.frequency) (*params)["frequency"] = o.frequency;
  if (o.fit != d.fit) (*params)["fit"] = o.fit;
  if (o.score != d.score) (*params)["score"] = o.score;
  if (o.seed != d.seed) (*params)["seed"] = o.seed;
  if (o.outliers != d.outliers) {
    (*params)["outliers"] = o.outliers;
    (*params)["outlier_sigma"] = o.outlier_sigma;
  }
}

}  // namespace

const OptionList<ClustersOptions>& ClustersOptionFields() {
  using O = ClustersOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Embed(&O::kmeans, KMeansOptionFields())  // k, n_init, max_iter, tol
          .Add(COMAND_OPTION(O,
                             features,
                             "what is clustered: [A, F, B], [A, A*F, B], "
                             "plus phase, PCA of the raw window, per-window "
                             "mean and std, or their PCA (models.md §6)")
                   .OneOf({"afb",
                           "afb_speed",
                           "afb_phase",
                           "pca_raw",
                           "mean_std",
                           "mean_std_pca"}))
          .Add(COMAND_OPTION(O,
                             frequency,
                             "how F enters the afb features: raw F (the "
                             "paper) or ln F")
                   .OneOf({"raw", "log"})
                   .NotParam())
          .Add(COMAND_OPTION(O,
                             subset,
                             "motions clustered: all, those of 2-4 s, or "
                             "auto (by source, models.md §6)")
                   .OneOf({"auto", "all", "paper_2to4s"}))
          .Add(COMAND_OPTION(O,
                             fit,
                             "windows k-means (and the feature scaling) is "
                             "fitted on: all, or the train-split motions' "
                             "(the rest go to the nearest centroid)")
                   .OneOf({"all", "train"})
                   .NotParam())
          .Add(COMAND_OPTION(O,
                             score,
                             "windows the quality figures (nmi, ari, purity, "
                             "ablation) cover: all, or the test-split "
                             "motions'")
                   .OneOf({"all", "test"})
                   .NotParam())
          .Add(COMAND_OPTION(O,
                             seed,
                             "k-means and t-SNE seed; 0 = the run's seed "
                             "(vary it without changing the ingest split)")
                   .NotParam())
          .Add(COMAND_OPTION(O,
                             outliers,
                             "none, or sigma: flag members farther than "
                             "mean + outlier_sigma std from their centroid "
                             "and leave them out of names and Table 1")
                   .OneOf({"none", "sigma"})
                   .NotParam())
          .Add(COMAND_OPTION(O,
                             outlier_sigma,
                             "standard deviations of the outlier rule "
                             "(outliers: sigma)")
                   .Gt(0)
                   .NotParam())
          .Add(COMAND_OPTION(
              O, ablation, "also score the other feature choices"))
          .Add(COMAND_OPTION(O, perplexity, "t-SNE perplexity").Gt(1))
          .Add(COMAND_OPTION(O, tsne_iterations, "t-SNE gradient steps").Gt(0))
          .Params(AddNonDefaultParams);
  return list;
}

std::vector<OptionDoc> ClustersOptionDocs() {
  return ClustersOptionFields().Docs("clusters");
}

void ClustersOptions::Check(const ConfigNode& n) const {
  ClustersOptionFields().CheckRanges(*this, n);
}

ClustersOptions ReadClustersOptions(const ConfigNode& n) {
  return ClustersOptionFields().Read(n);
}

Json ClustersOptions::ToJson() const {
  return ClustersOptionFields().ToJson(*this);
}

}  // namespace comand::clusters
