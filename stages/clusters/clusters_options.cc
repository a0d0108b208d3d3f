#include "stages/clusters/clusters_options.h"

namespace comand::clusters {

const OptionList<ClustersOptions>& ClustersOptionFields() {
  using O = ClustersOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Embed(&O::kmeans, KMeansOptionFields())  // k, n_init, max_iter, tol
          .Add(COMAND_OPTION(O, features, "what is clustered")
                   .OneOf({"afb", "afb_phase", "pca_raw", "mean_std"}))
          .Add(COMAND_OPTION(O,
                             subset,
                             "motions clustered: all, those of 2-4 s, or "
                             "auto (by source, models.md §6)")
                   .OneOf({"auto", "all", "paper_2to4s"}))
          .Add(COMAND_OPTION(
              O, ablation, "also score the other feature choices"))
          .Add(COMAND_OPTION(O, perplexity, "t-SNE perplexity").Gt(1))
          .Add(COMAND_OPTION(O, tsne_iterations, "t-SNE gradient steps").Gt(0));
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
