#pragma once
// The per-window features the clusters stage clusters (clusters.features,
// models.md §6), for the latent windows it selected. C = latent channels
// (the /afb columns / 3), Tw = pae.window_length, f(F) = F
// (clusters.frequency: raw, the paper) or ln F (log):
//   afb           [A, f(F), B]                       3C
//   afb_speed     [A, A * f(F), B]: A * F is the channel's speed; the
//                 frequency of a low-amplitude channel is noise    3C
//   afb_phase     [A, f(F), B, sin 2piP, cos 2piP]   5C
//   pca_raw       the normalised 67-d window, all Tw frames flattened
//                 (67 * Tw dims), projected on its top 3C principal
//                 components                        3C
//   mean_std      per dimension of the 67-d normalised feature its mean and
//                 population std over the window     134
//   mean_std_pca  mean_std z-scored, then projected on its top 3C principal
//                 components                        3C
// Everything that is fitted (the PCA mean and basis, the z-scoring
// statistics) is fitted on the `fit` windows (clusters.fit) and applied to
// all. Each matrix is returned before the stage's final per-dimension
// z-scoring (Standardise).

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::stages {
struct MotionStore;
}

namespace comand::clusters {

// The latents/latents.h5 datasets the stage reads.
struct Latents {
  RowMatrixXf afb;              // [N, 3C] f32: A (C), F (C), B (C)
  RowMatrixXf phase;            // [N, C] f32, in turns
  std::vector<int32_t> motion;  // [N] motion index
  std::vector<int32_t> centre;  // [N] centre frame
};
// Reads them; throws InputError naming the file and dataset.
Latents ReadLatents(const std::string& path);

// Every feature kind, in the ablation's order.
const std::vector<std::string>& FeatureKinds();
// True for afb, afb_speed, afb_phase (the kinds clusters.frequency acts on).
bool IsAfbFamily(const std::string& kind);
// The dimension of `kind` for C latent channels.
int64_t FeatureDims(const std::string& kind, int64_t channels);

// Z-scores each column of *x ([N, d] f32) with the mean and population std
// (floored at 1e-12) of the rows whose fit flag is set (fit: [N], or empty
// for all rows); sums in double.
void Standardise(RowMatrixXf* x, const std::vector<uint8_t>& fit);

// Builds the feature matrices of latent rows `rows`; keeps the raw windows
// [n, 67 * Tw] that pca_raw, mean_std and mean_std_pca share once built.
class FeatureBuilder {
 public:
  // References are kept: store, latents, rows and fit must outlive it.
  FeatureBuilder(const stages::MotionStore& store,
                 const Latents& latents,
                 const std::vector<int64_t>& rows,
                 const std::vector<uint8_t>& fit,
                 int window_length);
  // [n, FeatureDims(kind, C)] f32 of `kind` with frequency "raw" | "log".
  // Throws InputError naming clusters.features when 3C exceeds the
  // dimension PCA starts from.
  RowMatrixXf Build(const std::string& kind, const std::string& frequency);

 private:
  RowMatrixXf AfbFamily(const std::string& kind,
                        const std::string& frequency) const;
  RowMatrixXf MeanStd();
  RowMatrixXf Pca(const RowMatrixXf& x, const std::string& kind) const;
  const RowMatrixXf& Raw();

  const stages::MotionStore& store_;
  const Latents& latents_;
  const std::vector<int64_t>& rows_;
  const std::vector<uint8_t>& fit_;
  int window_length_;
  RowMatrixXf raw_;  // empty until Raw()
};

}  // namespace comand::clusters
