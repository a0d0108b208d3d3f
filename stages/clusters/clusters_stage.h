#pragma once
// clang-format off
// The `clusters` stage (architecture.md §1, §4; models.md §6): k-means on
// the latents of the windows that `clusters.subset` selects, cluster names
// from the captions, quality against labels, an ablation over feature
// choices, and a t-SNE picture. Outputs in clusters/:
//   clusters.h5   /assignment [N] i32, /features [N, d] f32 (z-scored),
//                 /centroids [K, d] f32, /window_index [N] i32 (row in
//                 latents/latents.h5), /tsne [N, 2] f32
//   report.json   k, n_windows, inertia, clusters[] (id, size, name,
//                 top_words, mixed), label/nmi/ari/purity/nmi_verb where
//                 labels exist, ablation[] (features, nmi, ari, purity)
//   report.md     the cluster table (the paper's Table 1) and the ablation
//   tsne.png      t-SNE coloured by cluster; tsne_labels.png by label
//   samples/      per cluster the 3 windows nearest its centroid as joint
//                 positions cluster_<id>_<k>.npy [Tw, 22, 3] f32 (render with
//                 tools/render_motion.py) and cluster_<id>_<k>.bvh on the
//                 target skeleton (opens in Blender), listed in
//                 samples/index.json
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::stage::clusters {

// Inputs: ingest, latents. Options: stages/clusters/clusters_options.h.
StageSpec Spec();
StageReport Run(const RunContext& context);

}  // namespace comand::stage::clusters
