#pragma once
// The clusters stage's array and picture files (formats in clusters_stage.h):
// clusters.h5, the t-SNE pictures, samples/ (each cluster's windows nearest
// its centroid as joints and BVH) and pictures/ (a stick-figure strip of each
// cluster's nearest inlier window). Each writer appends what it wrote,
// relative to the stage folder, to report->outputs.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/engine/stage.h"
#include "stages/clusters/cluster_features.h"
#include "stages/clusters/cluster_naming.h"
#include "stages/clusters/clusters_options.h"
#include "stages/kmeans/kmeans.h"

namespace comand::stages {
struct MotionStore;
}

namespace comand::clusters {

// The clustered windows: latent rows and the clustered, z-scored features.
struct ClusteredWindows {
  const stages::MotionStore* store = nullptr;
  const Latents* latents = nullptr;
  const std::vector<int64_t>* rows = nullptr;  // [n] rows of the latents
  const RowMatrixXf* x = nullptr;              // [n, d] f32, z-scored
  int window_length = 41;                      // Tw frames
};

// samples/cluster_<id>_<k>.npy and .bvh for the kSamplesPerCluster members
// nearest each centroid, and samples/index.json.
void WriteSamples(const RunContext& ctx,
                  const ClusteredWindows& w,
                  const KMeansResult& km,
                  const std::vector<ClusterName>& names,
                  StageReport* report);

// pictures/cluster_<id>.png (two-digit id): 5 poses (frames 0, Tw/4, Tw/2,
// 3Tw/4, Tw-1) of the inlier member nearest each centroid, front view (x
// to the right = the body's left, y up) on the HumanML3D skeleton
// (pipeline/core/motion/skeleton.h kParents; left side blue, right red).
// inlier: [n] (empty: all). Replaces the folder's earlier contents.
// Returns [k] the pictures' paths relative to the stage folder, "" for a
// cluster without inliers.
std::vector<std::string> WritePictures(const RunContext& ctx,
                                       const ClusteredWindows& w,
                                       const KMeansResult& km,
                                       const std::vector<uint8_t>& inlier,
                                       const std::vector<ClusterName>& names,
                                       StageReport* report);

// The t-SNE of w.x ([n, 2] f32, seeded with `seed`) and tsne.png (by
// cluster) and, when the store has content labels, tsne_labels.png.
RowMatrixXf WriteTsne(const RunContext& ctx,
                      const ClustersOptions& options,
                      uint64_t seed,
                      int threads,
                      const ClusteredWindows& w,
                      const KMeansResult& km,
                      const std::vector<ClusterName>& names,
                      const std::vector<int32_t>& content,
                      StageReport* report);

// clusters.h5: /assignment, /features, /centroids, /window_index, /tsne.
void WriteClustersH5(const RunContext& ctx,
                     const ClusteredWindows& w,
                     const KMeansResult& km,
                     const RowMatrixXf& xy);

}  // namespace comand::clusters
