#pragma once
// Options of the `generate` stage (config section `generate`, models.md §5,
// evaluation.md §11.1–11.2): the matching keys (flann_trees, flann_checks,
// match_exact, match_k; stages/matching/match_options.h) and the
// multimodality draws. Torch-free so the binary validates configs without the
// plugin. Keys: `comand config --stage generate` (docs/config.md).

#include <cstdint>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"
#include "stages/matching/match_options.h"

namespace comand::generate {

struct GenerateOptions {
  matching::MatchOptions match;
  bool multimodality = true;     // make the stochastic-matching draws
  int64_t mm_num_samples = 100;  // test items of the multimodality set
  int64_t mm_num_repeats = 30;   // stochastic draws per item

  // The resolved options (the stage's params).
  Json ToJson() const;
};

// Reads and checks the `generate` section; unknown keys are errors.
GenerateOptions ReadGenerateOptions(const ConfigNode& node);
// The fields: the matching keys, then the stage's own.
const OptionList<GenerateOptions>& GenerateOptionFields();
std::vector<OptionDoc> GenerateOptionDocs();

}  // namespace comand::generate
