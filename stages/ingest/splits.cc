#include "stages/ingest/splits.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace comand::stages {

std::vector<Split> StratifiedSplits(const std::vector<std::string>& labels,
                                    const std::vector<double>& fractions,
                                    uint64_t seed) {
  std::map<std::string, std::vector<int64_t>>
      groups;  // sorted by label: a fixed rank
  for (size_t i = 0; i < labels.size(); ++i)
    groups[labels[i]].push_back(static_cast<int64_t>(i));
  std::vector<Split> out(labels.size(), Split::kTrain);
  uint64_t rank = 0;
  for (auto& [label, items] : groups) {
    std::mt19937_64 rng(seed + rank++);
    // Fisher-Yates with our own draws: std::shuffle's use of the engine is
    // implementation-defined, this is not.
    for (size_t i = items.size(); i > 1; --i) {
      const size_t j = static_cast<size_t>(rng() % i);
      std::swap(items[i - 1], items[j]);
    }
    const double n = static_cast<double>(items.size());
    const size_t n_train =
        items.size() == 1 ? 1
                          : static_cast<size_t>(std::lround(fractions[0] * n));
    const size_t n_val =
        std::min(items.size() - std::min(items.size(), n_train),
                 static_cast<size_t>(std::lround(fractions[1] * n)));
    for (size_t k = 0; k < items.size(); ++k) {
      out[items[k]] = k < n_train           ? Split::kTrain
                      : k < n_train + n_val ? Split::kVal
                                            : Split::kTest;
    }
  }
  return out;
}

}  // namespace comand::stages
