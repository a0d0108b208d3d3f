#pragma once
// Train/val/test splits for sources without split files (architecture.md §5):
// stratified by label, seeded.

#include <cstdint>
#include <string>
#include <vector>

#include "stages/ingest/motion_store.h"

namespace comand::stages {

// Assigns a split to each of `labels.size()` items: within each label
// (items in index order, shuffled by std::mt19937_64(seed + label rank)),
// the first round(f_train * n) go to train, the next round(f_val * n) to
// val, the rest to test; a label with one item goes to train. Depends on
// the labels and the seed only.
std::vector<Split> StratifiedSplits(const std::vector<std::string>& labels,
                                    const std::vector<double>& fractions,
                                    uint64_t seed);

}  // namespace comand::stages
