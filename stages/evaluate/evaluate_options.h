#pragma once
// Options of the `evaluate` stage (config section `evaluate`): the protocol
// of evaluation.md §5 with this project's small-data rules (§11.2).
// Torch-free so that the binary validates configs without the plugin.

#include <cstdint>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::evaluate {

// Multi-action scoring (evaluate/multiaction.json, eval/multiaction.h):
// composed 2- and 3-action sequences of kSegmentSeconds per action scored
// by an action classifier, against a cross-fade baseline of real clips.
struct MultiActionOptions {
  bool enabled = true;             // evaluate.multiaction
  int64_t sequences = 100;         // evaluate.multiaction_sequences per setting
  double min_share = 0.5;          // evaluate.multiaction_min_share: a
                                   // cluster is an action when this share of
                                   // its windows carries one label
  int64_t classifier_steps = 600;  // evaluate.classifier_steps
  int64_t classifier_hidden = 128;  // evaluate.classifier_hidden (GRU width)

  static constexpr double kSegmentSeconds = 3.0;    // per action
  static constexpr double kFadeSeconds = 0.5;       // baseline cross-fade
  static constexpr double kBoundarySeconds = 0.25;  // transition jerk ±
  static constexpr double kFootHeight = 0.05;       // m, foot contact

  // Entries under the field names (evaluate's params "multiaction").
  Json ToJson() const;
};

struct EvaluateOptions {
  int64_t replications = 20;   // whole procedure repeated (§5.8)
  int64_t crops_per_item = 1;  // visits of each test item per pass (§11.2)
  int64_t batch_size = 128;    // evaluator batch (does not change numbers)
  MultiActionOptions multiaction;

  // The params: batch_size does not change the numbers.
  Json ToJson() const;
};

// Reads and checks the section; unknown keys are errors naming the line.
EvaluateOptions ReadEvaluateOptions(const ConfigNode& node);
// The fields: the multi-action keys sit in the `evaluate` section.
const OptionList<MultiActionOptions>& MultiActionOptionFields();
const OptionList<EvaluateOptions>& EvaluateOptionFields();
std::vector<OptionDoc> EvaluateOptionDocs();

}  // namespace comand::evaluate
