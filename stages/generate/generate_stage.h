#pragma once
// The `generate` stage, as the stage table declares it
// (pipeline/engine/stage.h). Fills the generation cache for every evaluation
// key (architecture.md §1). Inputs: ingest, latents, l2m, t2l. Options:
// stages/generate/generate_options.h. Body: stages/generate/torch/.

#include "pipeline/engine/stage.h"

namespace comand::stage::generate {

StageSpec Spec();
// The body: in the torch plugin only (torch/generate_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::generate
