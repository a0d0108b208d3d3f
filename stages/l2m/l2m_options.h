#pragma once
// Options of the Latent-to-Motion regressor (config section `l2m`, models.md
// §3, §7). Torch-free and header-only, so that the `comand` binary (registry,
// status, config validation) reads them without libtorch; the `l2m` stage in
// the torch plugin reads the same struct. The latent width 3C comes from the
// PAE and the motion width (67) from the data: neither is a key.

#include <cstdint>
#include <string>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"

namespace comand::stages {

struct L2mOptions {
  int64_t model_dim = 256;          // d: transformer width
  int64_t ff_dim = 1024;            // feed-forward width
  int64_t num_layers = 6;           // layers of each encoder and of the decoder
  int64_t num_heads = 4;            // attention heads (divides model_dim)
  double dropout = 0.1;             // everywhere (PE, attention, FF)
  int64_t max_frames = 196;         // longer training clips are cropped (§3)
  int64_t batch_size = 32;          // clips per step
  int64_t epochs = 300;             // budget in epochs
  int64_t steps = 0;                // > 0: budget in steps, overrides epochs
  double lr = 1e-4;                 // AdamW, constant
  double weight_decay = 0.01;       // AdamW (PyTorch's default)
  double blank_probability = 0.2;   // per latent, training only (§3)
  double similarity_weight = 1e-5;  // weight of SL1(z_L, z_M)

  void Check(const ConfigNode& n) const {
    CheckGt(n, "model_dim", static_cast<double>(model_dim), 0);
    CheckGt(n, "ff_dim", static_cast<double>(ff_dim), 0);
    CheckGt(n, "num_layers", static_cast<double>(num_layers), 0);
    CheckGt(n, "num_heads", static_cast<double>(num_heads), 0);
    if (model_dim % num_heads != 0) {
      throw InputError(n.SourceOf("num_heads"),
                       n.KeyPath("num_heads"),
                       "must divide model_dim (" + std::to_string(model_dim) +
                           "), got " + std::to_string(num_heads));
    }
    CheckGe(n, "dropout", dropout, 0);
    CheckLe(n, "dropout", dropout, 0.9);
    CheckGe(n, "max_frames", static_cast<double>(max_frames), 40);
    CheckLe(n, "max_frames", static_cast<double>(max_frames), 196);
    CheckGt(n, "batch_size", static_cast<double>(batch_size), 0);
    if (steps == 0) CheckGt(n, "epochs", static_cast<double>(epochs), 0);
    CheckGe(n, "steps", static_cast<double>(steps), 0);
    CheckGt(n, "lr", lr, 0);
    CheckGe(n, "weight_decay", weight_decay, 0);
    CheckGe(n, "blank_probability", blank_probability, 0);
    CheckLe(n, "blank_probability", blank_probability, 1);
    CheckGe(n, "similarity_weight", similarity_weight, 0);
  }

  // The resolved options that determine the stage's outputs.
  Json ToJson() const {
    return {{"model_dim", model_dim},
            {"ff_dim", ff_dim},
            {"num_layers", num_layers},
            {"num_heads", num_heads},
            {"dropout", dropout},
            {"max_frames", max_frames},
            {"batch_size", batch_size},
            {"epochs", epochs},
            {"steps", steps},
            {"lr", lr},
            {"weight_decay", weight_decay},
            {"blank_probability", blank_probability},
            {"similarity_weight", similarity_weight}};
  }
};

// Reads the `l2m` section (absent keys keep their defaults) and checks it.
inline L2mOptions ReadL2mOptions(const ConfigNode& n) {
  L2mOptions o;
  n.Read("model_dim", &o.model_dim);
  n.Read("ff_dim", &o.ff_dim);
  n.Read("num_layers", &o.num_layers);
  n.Read("num_heads", &o.num_heads);
  n.Read("dropout", &o.dropout);
  n.Read("max_frames", &o.max_frames);
  n.Read("batch_size", &o.batch_size);
  n.Read("epochs", &o.epochs);
  n.Read("steps", &o.steps);
  n.Read("lr", &o.lr);
  n.Read("weight_decay", &o.weight_decay);
  n.Read("blank_probability", &o.blank_probability);
  n.Read("similarity_weight", &o.similarity_weight);
  n.RejectUnknownKeys({"model_dim",
                       "ff_dim",
                       "num_layers",
                       "num_heads",
                       "dropout",
                       "max_frames",
                       "batch_size",
                       "epochs",
                       "steps",
                       "lr",
                       "weight_decay",
                       "blank_probability",
                       "similarity_weight"});
  o.Check(n);
  return o;
}

}  // namespace comand::stages
