#pragma once
// The `latents` stage, as the stage table declares it
// (pipeline/engine/stage.h). A, F, B (and P) of every latent window from the
// trained PAE into latents/latents.h5 (layout in stages/pae/torch/pae_stage.h).
// Inputs: ingest, windows, pae. Options: the `pae` section (a parameter of
// both).

#include "pipeline/engine/stage.h"

namespace comand::stage::latents {

StageSpec Spec();
// The body: in the torch plugin only (torch/latents_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::latents
