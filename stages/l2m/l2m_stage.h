#pragma once
// The `l2m` stage, as the stage table declares it (pipeline/engine/stage.h).
// Trains the Latent-to-Motion transformer (models.md §3). Inputs: ingest,
// latents. Options: stages/l2m/l2m_options.h. Body and outputs:
// stages/l2m/torch/l2m_stage.h.

#include "pipeline/engine/stage.h"

namespace comand::stage::l2m {

StageSpec Spec();
// The body: in the torch plugin only (torch/l2m_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::l2m
