#include "stages/clusters/clusters_options.h"

namespace comand::clusters {

void ClustersOptions::Check(const ConfigNode& n) const {
  kmeans.Check(n);
  CheckOneOf(
      n, "features", features, {"afb", "afb_phase", "pca_raw", "mean_std"});
  CheckOneOf(n, "subset", subset, {"auto", "all", "paper_2to4s"});
  CheckGt(n, "perplexity", perplexity, 1);
  CheckGt(n, "tsne_iterations", tsne_iterations, 0);
}

ClustersOptions ReadClustersOptions(const ConfigNode& n) {
  ClustersOptions o;
  o.kmeans = ReadKMeansOptions(n);  // k, n_init, max_iter, tol
  n.Read("features", &o.features);
  n.Read("subset", &o.subset);
  n.Read("ablation", &o.ablation);
  n.Read("perplexity", &o.perplexity);
  n.Read("tsne_iterations", &o.tsne_iterations);
  n.RejectUnknownKeys({"k",
                       "n_init",
                       "max_iter",
                       "tol",
                       "features",
                       "subset",
                       "ablation",
                       "perplexity",
                       "tsne_iterations"});
  o.Check(n);
  return o;
}

Json ClustersOptions::ToJson() const {
  return {{"k", kmeans.k},
          {"n_init", kmeans.n_init},
          {"max_iter", kmeans.max_iter},
          {"tol", kmeans.tol},
          {"features", features},
          {"subset", subset},
          {"ablation", ablation},
          {"perplexity", perplexity},
          {"tsne_iterations", tsne_iterations}};
}

}  // namespace comand::clusters
