#pragma once
// The `evaluate` stage, as the stage table declares it
// (pipeline/engine/stage.h). Table 3 metrics and the multi-action scores
// (evaluation.md). Inputs: ingest, windows, latents, clusters, l2m, ik,
// evaluator. Options: stages/evaluate/evaluate_options.h. Body:
// stages/evaluate/torch/.

#include "pipeline/engine/stage.h"

namespace comand::stage::evaluate {

StageSpec Spec();
// The body: in the torch plugin only (torch/evaluate_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::evaluate
