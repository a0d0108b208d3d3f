#pragma once
// Options of the PAE (config section `pae`, models.md §1, §7). They live
// outside stages/torch so that `comand status` and config validation never
// load libtorch; the torch stages read the same struct.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::stages {

struct PaeOptions {
  std::string input =
      "position";  // position | position_velocity | velocity: which channels
                   // of the 263-d feature the PAE reads (PaeInputChannels)
  int64_t input_channels =
      67;  // D: the number of input channels; from `input`, not a key
  int64_t hidden_channels =
      22;  // H: encoder/decoder width (D / 3 in the reference)
  int64_t latent_channels =
      8;  // C: phase channels; the latent [A, F, B] is 3C wide
  int64_t window_length =
      41;  // Tw, odd: 2 s at 20 fps + 1 (also the windows stage's window)
  double window_seconds =
      2.0;  // (Tw - 1) / 20 fps, not a key: t spans +-window_seconds/2,
            // FFT bins f_k = k / window_seconds Hz
  int64_t batch_size = 32;  // windows per step
  int64_t epochs = 10;      // budget in epochs (one cosine period)
  int64_t steps = 0;        // > 0: budget in steps, overrides epochs
  double lr = 1e-4;  // peak learning rate (cosine to lr_min, models.md §1.3)
  double lr_min = 1e-7;        // learning rate at the end of the period
  double weight_decay = 1e-4;  // base of the normalised multiplicative decay
  int64_t seed = 0;  // 0: the run's seed; else the PAE's own (initial weights
                     // and batches), so an ablation can vary it alone

  // Throws InputError naming the config line and `pae.<key>` of the first bad
  // field: sizes > 0, window_length odd, lr > 0, 0 <= lr_min <= lr,
  // weight_decay >= 0, steps >= 0, epochs > 0 unless steps > 0.
  void Check(const ConfigNode& node) const;
  // The resolved options that determine the pae and latents outputs (both
  // stages' params; window_seconds included, input_channels not: the data
  // defines it).
  Json ToJson() const;
};

// The feature channels (indices into the 263-d HumanML3D feature,
// humanml3d-format.md) of PAE input `input`: "position" = root (4) + RIC
// (63), dims 0..66 (models.md §1.4, the default); "velocity" = root (4) +
// the 22 local joint velocities, dims 193..258 (DeepPhase's input, 70);
// "position_velocity" = both (133). Throws std::invalid_argument otherwise.
std::vector<int> PaeInputChannels(const std::string& input);

// Reads the `pae` section (absent keys keep their defaults) and checks it;
// input_channels follows `input`.
PaeOptions ReadPaeOptions(const ConfigNode& node);
// The fields of the `pae` section (input_channels and window_seconds are not
// keys).
const OptionList<PaeOptions>& PaeOptionFields();
std::vector<OptionDoc> PaeOptionDocs();

}  // namespace comand::stages
