#pragma once
// The `t2l` stage, as the stage table declares it (pipeline/engine/stage.h).
// Trains the Text-to-Latent transformer (models.md §4). Inputs: ingest,
// latents. Options: stages/t2l/t2l_options.h. Body and outputs:
// stages/t2l/torch/t2l_stage.h.

#include "pipeline/engine/stage.h"

namespace comand::stage::t2l {

StageSpec Spec();
// The body: in the torch plugin only (torch/t2l_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::t2l
