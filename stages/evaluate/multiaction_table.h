#pragma once
// The multi-action table (evaluate/multiaction.json, written by the evaluate
// stage, stages/evaluate/torch/multiaction_eval.h) in Markdown: per setting (2
// and 3 actions per sequence) the COMAND row and the cross-fade baseline row
// with segment and sequence accuracy, transition jerk (near-boundary over
// within-segment jerk) and foot skating, then the classifier and the
// actions used. A file with "skipped" prints the reason instead.

#include <string>

#include "pipeline/core/json_io.h"

namespace comand::report {

std::string FormatMultiActionTable(const Json& multiaction);

}  // namespace comand::report
