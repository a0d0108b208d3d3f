#pragma once
// Options of the evaluator (config section `evaluator`, models.md §7,
// evaluation.md §11.3). Torch-free and header-only, so that the `comand`
// binary (registry, status, config validation) reads them without libtorch;
// the `evaluator` stage in the torch plugin reads the same struct.

#include <cstdint>
#include <string>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"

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

  void Check(const ConfigNode& n) const {
    CheckGt(n, "text_hidden", static_cast<double>(text_hidden), 0);
    CheckGt(n, "motion_hidden", static_cast<double>(motion_hidden), 0);
    CheckGt(n, "movement_hidden", static_cast<double>(movement_hidden), 0);
    CheckGt(n, "embedding_size", static_cast<double>(embedding_size), 0);
    CheckGt(n, "batch_size", static_cast<double>(batch_size), 1);
    if (steps == 0) CheckGt(n, "epochs", static_cast<double>(epochs), 0);
    CheckGe(n, "steps", static_cast<double>(steps), 0);
    CheckGt(n, "lr", lr, 0);
    CheckGt(n, "margin", margin, 0);
    CheckGt(n, "clip_norm", clip_norm, 0);
  }

  // The resolved options that determine the stage's outputs.
  Json ToJson() const {
    if (!weights.empty()) return {{"weights", weights}};
    return {{"text_hidden", text_hidden},
            {"motion_hidden", motion_hidden},
            {"movement_hidden", movement_hidden},
            {"embedding_size", embedding_size},
            {"batch_size", batch_size},
            {"epochs", epochs},
            {"steps", steps},
            {"lr", lr},
            {"margin", margin},
            {"clip_norm", clip_norm}};
  }
};

// Reads the `evaluator` section (absent keys keep their defaults) and checks
// it.
inline EvaluatorOptions ReadEvaluatorOptions(const ConfigNode& n) {
  EvaluatorOptions o;
  n.Read("weights", &o.weights);
  n.Read("text_hidden", &o.text_hidden);
  n.Read("motion_hidden", &o.motion_hidden);
  n.Read("movement_hidden", &o.movement_hidden);
  n.Read("embedding_size", &o.embedding_size);
  n.Read("batch_size", &o.batch_size);
  n.Read("epochs", &o.epochs);
  n.Read("steps", &o.steps);
  n.Read("lr", &o.lr);
  n.Read("margin", &o.margin);
  n.Read("clip_norm", &o.clip_norm);
  n.RejectUnknownKeys({"weights",
                       "text_hidden",
                       "motion_hidden",
                       "movement_hidden",
                       "embedding_size",
                       "batch_size",
                       "epochs",
                       "steps",
                       "lr",
                       "margin",
                       "clip_norm"});
  o.Check(n);
  return o;
}

}  // namespace comand::eval_torch
