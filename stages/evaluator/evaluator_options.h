#pragma once
// Options of the evaluator (config section `evaluator`, models.md §7,
// evaluation.md §11.3). Torch-free and header-only, so that the `comand`
// binary (registry, status, config validation) reads them without libtorch;
// the `evaluator` stage in the torch plugin reads the same struct.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::eval_torch {

struct EvaluatorOptions {
  // Converted weights (tools/convert_evaluator.py or an earlier run): when
  // set, the stage loads this file instead of training and every size comes
  // from the file. Relative paths are taken from the working directory.
  std::string weights;
  int64_t text_hidden = 512;        // text GRU state, input_emb, output_net.0
  int64_t motion_hidden = 1024;     // motion GRU state, input_emb, output_net.0
  int64_t movement_hidden = 512;    // both convolutions' channels and out_net
  int64_t embedding_size = 512;     // output of both encoders
  int64_t batch_size = 32;          // items per step (drop_last)
  int64_t epochs = 300;             // budget in epochs
  int64_t steps = 0;                // > 0: budget in steps, overrides epochs
  double lr = 1e-4;                 // Adam, both optimisers
  double margin = 10.0;             // contrastive margin M (evaluation.md §4)
  double clip_norm = 0.5;           // gradient-norm clipping per network
  int64_t unit_length = 4;          // frames per snippet (not a key)
  int64_t max_text_len = 20;        // tokens kept before sos/eos (not a key)
  int64_t max_motion_length = 196;  // padded frames (not a key)

  // Throws InputError naming the config line and `evaluator.<key>`.
  void Check(const ConfigNode& n) const;
  // The resolved options that determine the stage's outputs: just the
  // weights file when given.
  Json ToJson() const;
};

// The fields of the `evaluator` section.
inline const OptionList<EvaluatorOptions>& EvaluatorOptionFields() {
  using O = EvaluatorOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O,
                             weights,
                             "converted weights to load instead of training "
                             "(every size from the file); \"\": train")
                   .NotParam())
          .Add(COMAND_OPTION(
                   O, text_hidden, "text GRU state, input_emb, output_net.0")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             motion_hidden,
                             "motion GRU state, input_emb, output_net.0")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             movement_hidden,
                             "both convolutions' channels and out_net")
                   .Gt(0))
          .Add(
              COMAND_OPTION(O, embedding_size, "output of both encoders").Gt(0))
          .Add(COMAND_OPTION(O, batch_size, "items per step (drop_last)").Gt(1))
          .Add(COMAND_OPTION(O, epochs, "budget in epochs")
                   .Documented("> 0 unless steps > 0"))
          .Add(COMAND_OPTION(O, steps, "> 0: budget in steps, overrides epochs")
                   .Ge(0))
          .Add(COMAND_OPTION(O, lr, "Adam, both optimisers").Gt(0))
          .Add(COMAND_OPTION(
                   O, margin, "contrastive margin M (evaluation.md §4)")
                   .Gt(0))
          .Add(COMAND_OPTION(O, clip_norm, "gradient-norm clipping per network")
                   .Gt(0))
          .Add(COMAND_NOT_KEY(O, unit_length, "frames per snippet"))
          .Add(COMAND_NOT_KEY(O, max_text_len, "tokens kept before sos/eos"))
          .Add(COMAND_NOT_KEY(O, max_motion_length, "padded frames"))
          .Checked([](const O& o, const ConfigNode& n) { o.Check(n); })
          .Params([](const O& o, Json* params) {
            if (!o.weights.empty()) *params = {{"weights", o.weights}};
          });
  return list;
}
inline std::vector<OptionDoc> EvaluatorOptionDocs() {
  return EvaluatorOptionFields().Docs("evaluator");
}

inline void EvaluatorOptions::Check(const ConfigNode& n) const {
  EvaluatorOptionFields().CheckRanges(*this, n);
  if (steps == 0) CheckGt(n, "epochs", static_cast<double>(epochs), 0);
}
inline Json EvaluatorOptions::ToJson() const {
  return EvaluatorOptionFields().ToJson(*this);
}

// Reads the `evaluator` section (absent keys keep their defaults) and checks
// it.
inline EvaluatorOptions ReadEvaluatorOptions(const ConfigNode& n) {
  return EvaluatorOptionFields().Read(n);
}

}  // namespace comand::eval_torch
