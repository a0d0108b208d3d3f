#pragma once
// clang-format off
// The `clusters` stage (architecture.md §1, §4; models.md §6): k-means on
// the latents of the windows that `clusters.subset` selects, cluster names
// from the captions, quality against labels, an ablation over feature
// choices, optional outliers, take-away label files and a t-SNE picture.
//
// Options (stages/clusters/clusters_options.h): `features` (what is
// clustered, cluster_features.h), `frequency` (raw F or ln F), `fit`
// (k-means and the feature scaling fitted on all windows or on the
// train-split motions' windows, the rest assigned to the nearest centroid),
// `score` (the figures over all windows or the test-split motions'),
// `seed` (0 = the run's), `outliers` / `outlier_sigma` (outliers.h: members
// with d > mean(d) + sigma std(d) in their cluster keep their id but are
// left out of names, dominant labels and Table 1), `ablation`, t-SNE keys.
//
// Outputs in clusters/:
//   clusters.h5   /assignment [N] i32, /features [N, d] f32 (z-scored),
//                 /centroids [K, d] f32, /window_index [N] i32 (row in
//                 latents/latents.h5), /tsne [N, 2] f32
//   report.json   k, n_windows, inertia (over every clustered window),
//                 features, subset, fit, score, frequency, seed,
//                 outlier_rule (none | sigma), outlier_sigma (sigma),
//                 n_outliers, clusters[] (id, size = members, name,
//                 top_words, mixed = no verb dominates the name, outliers,
//                 and where labels exist dominant_label, label_share,
//                 label_mixed = share < 0.5), where labels exist label and
//                 nmi/ari/purity over the `score` set, nmi_verb (the same
//                 set against the coarse verb), quality {all: {nmi, ari,
//                 purity}, test: (when there are test windows), and with
//                 outliers all_inliers, test_inliers}, name_quality (share of
//                 labelled clusters whose name's first word is the lemma of
//                 their dominant label's verb; null without labels), and
//                 ablation[] (features, dims, fit, score, frequency for the
//                 afb family, nmi, ari, purity): every kind of
//                 cluster_features.h under the configured options, plus
//                 afb_paper (afb, raw F, fit all) when that differs
//   report.md     the cluster table (with the dominant label and, when
//                 flagged, outliers) and the ablation
//   labels.tsv    header `motion window start_s end_s cluster cluster_name
//                 distance outlier`, then one row per clustered latent
//                 window in latent order: the motion's name, the window's
//                 index j within its motion, the second it stands for
//                 (start_s = j, end_s = min(j + 1, N / 20) for an N-frame
//                 motion at 20 fps; the window is centred on frame
//                 min(20 j + 10, N - 1)), its cluster id and name, its
//                 distance to the centroid (z-scored feature space, %.4f)
//                 and 1 for an outlier (cluster_outputs.h)
//   motions.tsv   header `motion frames seconds segments`, then one row per
//                 motion with clustered windows: segments is its run-length
//                 merged cluster names over time, "walk 0–3 s, wave right
//                 hand 3–5 s"
//   table1.md     the paper's Table 1: per cluster id, name, size
//                 (inliers), outliers, dominant content label and its share,
//                 `mixed` when the share is under 50%, and its picture; then
//                 the name quality
//   pictures/     cluster_<id>.png (two-digit id): 5 poses of the inlier
//                 window nearest the cluster's centroid, front view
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
