#include "stages/pae/pae_options.h"

#include <stdexcept>

namespace comand::stages {

const OptionList<PaeOptions>& PaeOptionFields() {
  using O = PaeOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O,
                             input,
                             "channels of the 263-d feature the PAE reads: "
                             "position (0..66, the paper), velocity (root + "
                             "joint velocities, DeepPhase) or both")
                   .OneOf({"position", "position_velocity", "velocity"}))
          .Add(COMAND_NOT_KEY(O, input_channels, "D: from input"))
          .Add(COMAND_OPTION(O,
                             hidden_channels,
                             "H: encoder/decoder width (D / 3 in the "
                             "reference)")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             latent_channels,
                             "C: phase channels; the latent [A, F, B] is 3C "
                             "wide")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             window_length,
                             "Tw, frames: 2 s at 20 fps + 1 (also the windows "
                             "stage's window)")
                   .Ge(3)
                   .Odd("a centred window"))
          .Add(COMAND_NOT_KEY(
                   O, window_seconds, "s: (window_length - 1) / 20 fps")
                   .InParams())
          .Add(COMAND_OPTION(O, batch_size, "windows per step").Gt(0))
          .Add(COMAND_OPTION(O, epochs, "budget in epochs (one cosine period)")
                   .Documented("> 0 unless steps > 0"))
          .Add(COMAND_OPTION(O, steps, "> 0: budget in steps, overrides epochs")
                   .Ge(0))
          .Add(COMAND_OPTION(O,
                             lr,
                             "peak learning rate (cosine to lr_min, models.md "
                             "§1.3)")
                   .Gt(0))
          .Add(
              COMAND_OPTION(O, lr_min, "learning rate at the end of the period")
                  .Ge(0)
                  .Documented("<= lr"))
          .Add(COMAND_OPTION(O,
                             weight_decay,
                             "base of the normalised multiplicative decay")
                   .Ge(0))
          .Add(COMAND_OPTION(O,
                             seed,
                             "0: the run's seed; else the PAE's own (weights "
                             "and batches)")
                   .Ge(0))
          .Derive([](O* o) {
            o->input_channels =
                static_cast<int64_t>(PaeInputChannels(o->input).size());
            o->window_seconds = static_cast<double>(o->window_length - 1) /
                                20.0;  // the store is at 20 fps
          })
          .Checked([](const O& o, const ConfigNode& n) { o.Check(n); });
  return list;
}

std::vector<int> PaeInputChannels(const std::string& input) {
  std::vector<int> channels;
  const bool position = input == "position" || input == "position_velocity";
  const bool velocity = input == "velocity" || input == "position_velocity";
  if (!position && !velocity)
    throw std::invalid_argument("unknown PAE input '" + input + "'");
  for (int c = 0; c < (position ? 67 : 4); ++c) channels.push_back(c);
  if (velocity) {
    for (int c = 193; c < 259; ++c) channels.push_back(c);
  }
  return channels;
}

std::vector<OptionDoc> PaeOptionDocs() { return PaeOptionFields().Docs("pae"); }

void PaeOptions::Check(const ConfigNode& n) const {
  PaeOptionFields().CheckRanges(*this, n);
  if (steps == 0) CheckGt(n, "epochs", static_cast<double>(epochs), 0);
  CheckLe(n, "lr_min", lr_min, lr);
}

Json PaeOptions::ToJson() const { return PaeOptionFields().ToJson(*this); }

PaeOptions ReadPaeOptions(const ConfigNode& n) {
  return PaeOptionFields().Read(n);
}

}  // namespace comand::stages
