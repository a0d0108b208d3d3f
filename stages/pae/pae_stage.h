#pragma once
// The `pae` stage, as the stage table declares it (pipeline/engine/stage.h).
// Trains the Periodic Autoencoder on the training windows (models.md §1):
// pae/model.pt, pae/train.json; checkpoints every epoch, bit-exact resume.
// Inputs: ingest, windows. Options: stages/pae/pae_options.h. Body and
// outputs: stages/pae/torch/pae_stage.h.

#include "pipeline/engine/stage.h"

namespace comand::stage::pae {

StageSpec Spec();
// The body: in the torch plugin only (torch/pae_stage.cc).
StageReport Run(const RunContext& context);

}  // namespace comand::stage::pae
