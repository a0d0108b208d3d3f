#pragma once
// Agreement between a clustering and reference labels (models.md §6):
// NMI (arithmetic normalisation), ARI (Hubert-Arabie) and purity, with the
// exact formulas and degenerate cases of scikit-learn 1.2.
//
// Inputs are parallel vectors of int32 labels of any values; items whose
// truth label is negative (unlabelled) are ignored. Sizes must match.

#include <cstdint>
#include <vector>

namespace comand::clusters {

// sklearn.metrics.normalized_mutual_info_score(truth, predicted) with
// average_method="arithmetic": MI / mean(H(truth), H(predicted)), natural
// logs. 1 when both labelings have one cluster (or no items), 0 when MI is 0.
double NormalizedMutualInfo(const std::vector<int32_t>& predicted,
                            const std::vector<int32_t>& truth);

// sklearn.metrics.adjusted_rand_score(truth, predicted) from the pair
// confusion matrix, computed exactly in 128-bit integers; 1 when there are no
// disagreeing pairs (identical partitions, one cluster each, few items).
double AdjustedRandIndex(const std::vector<int32_t>& predicted,
                         const std::vector<int32_t>& truth);

// (1/N) sum over predicted clusters of the count of its most frequent truth
// label. 0 when no item is labelled.
double Purity(const std::vector<int32_t>& predicted,
              const std::vector<int32_t>& truth);

}  // namespace comand::clusters
