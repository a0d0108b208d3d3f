#pragma once
// Options of the Text-to-Latent dual encoder (config section `t2l`,
// models.md §4, §7). Torch-free and header-only, like l2m_options.h. The
// latent width 3C comes from the PAE and is not a key.

#include <cstdint>
#include <string>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"

namespace comand::stages {

struct T2lOptions {
  // Per-token text features: "word_vectors" (the 100-d wink table,
  // text::DefaultWordVectorsPath()) or "hashed_bag" (learned embeddings of
  // hashed words, for tests without the table; models.md §4).
  std::string text_features = "word_vectors";
  int64_t text_dim = 100;       // width of the hashed-bag embeddings (not a
                                // key for word vectors: the table's width)
  int64_t hash_buckets = 4096;  // hashed-bag table size
  int64_t model_dim = 256;
  int64_t ff_dim = 1024;
  int64_t num_layers = 6;
  int64_t num_heads = 4;
  double dropout = 0.1;
  int64_t batch_size = 32;
  int64_t epochs = 300;
  int64_t steps = 0;  // > 0: budget in steps, overrides epochs
  double lr = 1e-4;
  double weight_decay = 0.01;
  double similarity_weight = 1e-5;

  void Check(const ConfigNode& n) const {
    if (text_features != "word_vectors" && text_features != "hashed_bag") {
      throw InputError(
          n.SourceOf("text_features"),
          n.KeyPath("text_features"),
          "expected word_vectors or hashed_bag, got '" + text_features + "'");
    }
    CheckGt(n, "text_dim", static_cast<double>(text_dim), 0);
    CheckGt(n, "hash_buckets", static_cast<double>(hash_buckets), 0);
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
    CheckGt(n, "batch_size", static_cast<double>(batch_size), 0);
    if (steps == 0) CheckGt(n, "epochs", static_cast<double>(epochs), 0);
    CheckGe(n, "steps", static_cast<double>(steps), 0);
    CheckGt(n, "lr", lr, 0);
    CheckGe(n, "weight_decay", weight_decay, 0);
    CheckGe(n, "similarity_weight", similarity_weight, 0);
  }

  Json ToJson() const {
    return {{"text_features", text_features},
            {"text_dim", text_dim},
            {"hash_buckets", hash_buckets},
            {"model_dim", model_dim},
            {"ff_dim", ff_dim},
            {"num_layers", num_layers},
            {"num_heads", num_heads},
            {"dropout", dropout},
            {"batch_size", batch_size},
            {"epochs", epochs},
            {"steps", steps},
            {"lr", lr},
            {"weight_decay", weight_decay},
            {"similarity_weight", similarity_weight}};
  }
};

// Reads the `t2l` section (absent keys keep their defaults) and checks it.
inline T2lOptions ReadT2lOptions(const ConfigNode& n) {
  T2lOptions o;
  n.Read("text_features", &o.text_features);
  n.Read("text_dim", &o.text_dim);
  n.Read("hash_buckets", &o.hash_buckets);
  n.Read("model_dim", &o.model_dim);
  n.Read("ff_dim", &o.ff_dim);
  n.Read("num_layers", &o.num_layers);
  n.Read("num_heads", &o.num_heads);
  n.Read("dropout", &o.dropout);
  n.Read("batch_size", &o.batch_size);
  n.Read("epochs", &o.epochs);
  n.Read("steps", &o.steps);
  n.Read("lr", &o.lr);
  n.Read("weight_decay", &o.weight_decay);
  n.Read("similarity_weight", &o.similarity_weight);
  n.RejectUnknownKeys({"text_features",
                       "text_dim",
                       "hash_buckets",
                       "model_dim",
                       "ff_dim",
                       "num_layers",
                       "num_heads",
                       "dropout",
                       "batch_size",
                       "epochs",
                       "steps",
                       "lr",
                       "weight_decay",
                       "similarity_weight"});
  if (o.text_features == "word_vectors") o.text_dim = 100;
  o.Check(n);
  return o;
}

}  // namespace comand::stages
