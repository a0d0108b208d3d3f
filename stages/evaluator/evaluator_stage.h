#pragma once
// The `evaluator` stage, as the stage table declares it
// (pipeline/engine/stage.h). Trains (or loads) the evaluator's text and motion
// encoders (evaluation.md §3, §11.3). Inputs: ingest. Options:
// stages/evaluator/evaluator_options.h. Body: stages/evaluator/torch/.

#include "pipeline/engine/stage.h"

namespace comand::stage::evaluator {

StageSpec Spec();
// The body: in the torch plugin only (torch/evaluator_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::evaluator
