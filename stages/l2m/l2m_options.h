#pragma once
// Options of the Latent-to-Motion regressor (config section `l2m`, models.md
// §3, §7). Torch-free and header-only, so that the `comand` binary (registry,
// status, config validation) reads them without libtorch; the `l2m` stage in
// the torch plugin reads the same struct. The latent width 3C comes from the
// PAE and the motion width (67) from the data: neither is a key.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::stages {

// The transformer fields L2M and T2L share (keys, ranges and docs written
// once): model_dim, ff_dim, num_layers, num_heads, dropout.
template <typename O>
OptionList<O> WithTransformerFields(const OptionList<O>& list) {
  return list.Add(COMAND_OPTION(O, model_dim, "d: transformer width").Gt(0))
      .Add(COMAND_OPTION(O, ff_dim, "feed-forward width").Gt(0))
      .Add(COMAND_OPTION(
               O, num_layers, "layers of each encoder and of the decoder")
               .Gt(0))
      .Add(COMAND_OPTION(O, num_heads, "attention heads")
               .Gt(0)
               .Documented("divides model_dim"))
      .Add(COMAND_OPTION(O, dropout, "everywhere (PE, attention, FF)")
               .Ge(0)
               .Le(0.9));
}

// The training-budget fields they share: batch_size, epochs, steps, lr,
// weight_decay.
template <typename O>
OptionList<O> WithTrainingFields(const OptionList<O>& list) {
  return list.Add(COMAND_OPTION(O, batch_size, "clips per step").Gt(0))
      .Add(COMAND_OPTION(O, epochs, "budget in epochs")
               .Documented("> 0 unless steps > 0"))
      .Add(COMAND_OPTION(O, steps, "> 0: budget in steps, overrides epochs")
               .Ge(0))
      .Add(COMAND_OPTION(O, lr, "AdamW learning rate, constant").Gt(0))
      .Add(COMAND_OPTION(O, weight_decay, "AdamW (PyTorch's default)").Ge(0));
}

template <typename O>
OptionList<O> WithSimilarityWeight(const OptionList<O>& list) {
  return list.Add(
      COMAND_OPTION(O, similarity_weight, "weight of SL1(z_L, z_M)").Ge(0));
}

// The cross-field rules they share: num_heads divides model_dim; epochs > 0
// unless steps > 0.
template <typename O>
void CheckTransformerRules(const O& o, const ConfigNode& n) {
  if (o.model_dim % o.num_heads != 0) {
    throw InputError(n.SourceOf("num_heads"),
                     n.KeyPath("num_heads"),
                     "must divide model_dim (" + std::to_string(o.model_dim) +
                         "), got " + std::to_string(o.num_heads));
  }
  if (o.steps == 0) CheckGt(n, "epochs", static_cast<double>(o.epochs), 0);
}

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

  // Throws InputError naming the config line and `l2m.<key>`.
  void Check(const ConfigNode& n) const;
  // The resolved options that determine the stage's outputs.
  Json ToJson() const;
};

// The fields of the `l2m` section.
inline const OptionList<L2mOptions>& L2mOptionFields() {
  using O = L2mOptions;
  static const OptionList<O> list =
      WithSimilarityWeight(
          WithTrainingFields(
              WithTransformerFields(OptionList<O>())
                  .Add(COMAND_OPTION(O,
                                     max_frames,
                                     "longer training clips are cropped (§3)")
                           .Ge(40)
                           .Le(196)))
              .Add(COMAND_OPTION(
                       O, blank_probability, "per latent, training only (§3)")
                       .Ge(0)
                       .Le(1)))
          .Checked([](const O& o, const ConfigNode& n) { o.Check(n); });
  return list;
}
inline std::vector<OptionDoc> L2mOptionDocs() {
  return L2mOptionFields().Docs("l2m");
}

inline void L2mOptions::Check(const ConfigNode& n) const {
  L2mOptionFields().CheckRanges(*this, n);
  CheckTransformerRules(*this, n);
}
inline Json L2mOptions::ToJson() const {
  return L2mOptionFields().ToJson(*this);
}

// Reads the `l2m` section (absent keys keep their defaults) and checks it.
inline L2mOptions ReadL2mOptions(const ConfigNode& n) {
  return L2mOptionFields().Read(n);
}

}  // namespace comand::stages
