#pragma once
// clang-format off
// Options of the `generate` stage (config section `generate`, models.md §5,
// evaluation.md §11.1–11.2). Torch-free so the binary validates configs
// without the plugin.
//   flann_trees, flann_checks, match_exact, match_k   matching (models.md §5,
//                                 stages/matching/match_options.h)
//   multimodality   whether to make the stochastic-matching draws
//   mm_num_samples  test items of the multimodality set (min with n_items)
//   mm_num_repeats  stochastic draws per item (30)
// clang-format on

#include <cstdint>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "stages/matching/match_options.h"

namespace comand::generate {

struct GenerateOptions {
  matching::MatchOptions match;
  bool multimodality = true;
  int64_t mm_num_samples = 100;
  int64_t mm_num_repeats = 30;

  Json ToJson() const {
    return {{"flann_trees", match.trees},
            {"flann_checks", match.checks},
            {"match_exact", match.exact},
            {"match_k", match.k},
            {"multimodality", multimodality},
            {"mm_num_samples", mm_num_samples},
            {"mm_num_repeats", mm_num_repeats}};
  }
};

GenerateOptions ReadGenerateOptions(const ConfigNode& node);

}  // namespace comand::generate
