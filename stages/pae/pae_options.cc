#include "stages/pae/pae_options.h"

#include "pipeline/core/error.h"

namespace comand::stages {

void PaeOptions::Check(const ConfigNode& n) const {
  CheckGt(n, "hidden_channels", hidden_channels, 0);
  CheckGt(n, "latent_channels", latent_channels, 0);
  CheckGe(n, "window_length", window_length, 3);
  if (window_length % 2 == 0) {
    throw InputError(
        n.SourceOf("window_length"),
        n.KeyPath("window_length"),
        "must be odd (a centred window), got " + std::to_string(window_length));
  }
  CheckGt(n, "batch_size", batch_size, 0);
  if (steps == 0) CheckGt(n, "epochs", epochs, 0);
  CheckGe(n, "steps", steps, 0);
  CheckGt(n, "lr", lr, 0);
  CheckGe(n, "lr_min", lr_min, 0);
  CheckLe(n, "lr_min", lr_min, lr);
  CheckGe(n, "weight_decay", weight_decay, 0);
}

Json PaeOptions::ToJson() const {
  return {{"hidden_channels", hidden_channels},
          {"latent_channels", latent_channels},
          {"window_length", window_length},
          {"window_seconds", window_seconds},
          {"batch_size", batch_size},
          {"epochs", epochs},
          {"steps", steps},
          {"lr", lr},
          {"lr_min", lr_min},
          {"weight_decay", weight_decay}};
}

PaeOptions ReadPaeOptions(const ConfigNode& n) {
  PaeOptions o;
  n.Read("hidden_channels", &o.hidden_channels);
  n.Read("latent_channels", &o.latent_channels);
  n.Read("window_length", &o.window_length);
  n.Read("batch_size", &o.batch_size);
  n.Read("epochs", &o.epochs);
  n.Read("steps", &o.steps);
  n.Read("lr", &o.lr);
  n.Read("lr_min", &o.lr_min);
  n.Read("weight_decay", &o.weight_decay);
  n.RejectUnknownKeys({"hidden_channels",
                       "latent_channels",
                       "window_length",
                       "batch_size",
                       "epochs",
                       "steps",
                       "lr",
                       "lr_min",
                       "weight_decay"});
  o.window_seconds = static_cast<double>(o.window_length - 1) /
                     20.0;  // the store is at 20 fps
  o.Check(n);
  return o;
}

}  // namespace comand::stages
