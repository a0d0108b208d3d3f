#pragma once
// Options of the `evaluate` stage (config section `evaluate`): the protocol
// of evaluation.md §5 with this project's small-data rules (§11.2).
// Torch-free so that the binary validates configs without the plugin.

#include <cstdint>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"

namespace comand::evaluate {

struct EvaluateOptions {
  int64_t replications = 20;   // whole procedure repeated (§5.8)
  int64_t crops_per_item = 1;  // visits of each test item per pass (§11.2)
  int64_t batch_size = 128;    // evaluator batch (does not change numbers)

  Json ToJson() const {
    return {{"replications", replications}, {"crops_per_item", crops_per_item}};
  }
};

// Reads and checks the section; unknown keys are errors naming the line.
EvaluateOptions ReadEvaluateOptions(const ConfigNode& node);

// Bump when the evaluate stage's numbers change for the same inputs.
constexpr const char* kEvaluateCodeVersion = "1";

}  // namespace comand::evaluate
