#pragma once
// What the PAE stages read: the motion store and the window sets, with the
// PAE input gathered as tensors.

#include <string>
#include <vector>

#include <torch/types.h>

#include "pipeline/engine/stage.h"
#include "stages/ingest/motion_store.h"
#include "stages/pae/pae_options.h"
#include "stages/windows/windows.h"

namespace comand::torch_stages {

struct PaeData {
  stages::MotionStore store;
  std::vector<const RowMatrixXf*> features;  // per motion, into store
  stages::WindowSet train, latent;
  int window_length = 0;
  std::vector<int> channels;  // stages::PaeInputChannels(pae.input)

  // The normalised windows `indices` of `set`: [n, D, Tw] f32 on `device`
  // (D = channels.size()).
  torch::Tensor Gather(const stages::WindowSet& set,
                       const std::vector<int64_t>& indices,
                       torch::Device device) const;
};

// Reads ingest/motions.h5 and windows/windows.h5 of the run. Throws
// InputError when the windows were cut for another window length.
PaeData LoadPaeData(const RunContext& context,
                    const stages::PaeOptions& options);

// Reads the `pae` section of the run's config.
stages::PaeOptions PaeOptionsOf(const RunContext& context);

}  // namespace comand::torch_stages
