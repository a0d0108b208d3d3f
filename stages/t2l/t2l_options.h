#pragma once
// Options of the Text-to-Latent dual encoder (config section `t2l`,
// models.md §4, §7). Torch-free and header-only, like l2m_options.h, whose
// transformer and training fields it shares. The
// latent width 3C comes from the PAE and is not a key.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"
#include "stages/l2m/l2m_options.h"

namespace comand::stages {

struct T2lOptions {
  // Per-token text features: "word_vectors" (the 100-d wink table,
  // text::DefaultWordVectorsPath()) or "hashed_bag" (learned embeddings of
  // hashed words, for tests without the table; models.md §4).
  std::string text_features = "word_vectors";
  int64_t text_dim = 100;       // width of the hashed-bag embeddings (not a
                                // key for word vectors: the table's width)
  int64_t hash_buckets = 4096;  // hashed-bag table size
  int64_t model_dim = 256;      // the transformer and training fields are
  int64_t ff_dim = 1024;        // L2M's (l2m_options.h)
  int64_t num_layers = 6;
  int64_t num_heads = 4;
  double dropout = 0.1;
  int64_t batch_size = 32;
  int64_t epochs = 300;
  int64_t steps = 0;  // > 0: budget in steps, overrides epochs
  double lr = 1e-4;
  double weight_decay = 0.01;
  double similarity_weight = 1e-5;

  // Throws InputError naming the config line and `t2l.<key>`.
  void Check(const ConfigNode& n) const;
  Json ToJson() const;
};

// The fields of the `t2l` section: its text fields, then L2M's transformer
// and training fields.
inline const OptionList<T2lOptions>& T2lOptionFields() {
  using O = T2lOptions;
  static const OptionList<O> list =
      WithSimilarityWeight(
          WithTrainingFields(WithTransformerFields(
              OptionList<O>()
                  .Add(COMAND_OPTION(O,
                                     text_features,
                                     "per-token text features "
                                     "(models.md §4)")
                           .Documented("word_vectors | hashed_bag"))
                  .Add(COMAND_OPTION(O,
                                     text_dim,
                                     "hashed-bag embedding "
                                     "width (word vectors: "
                                     "the table's, 100)")
                           .Gt(0))
                  .Add(COMAND_OPTION(O, hash_buckets, "hashed-bag table size")
                           .Gt(0)))))
          .Derive([](O* o) {
            if (o->text_features == "word_vectors") o->text_dim = 100;
          })
          .Checked([](const O& o, const ConfigNode& n) { o.Check(n); });
  return list;
}
inline std::vector<OptionDoc> T2lOptionDocs() {
  return T2lOptionFields().Docs("t2l");
}

inline void T2lOptions::Check(const ConfigNode& n) const {
  if (text_features != "word_vectors" && text_features != "hashed_bag") {
    throw InputError(
        n.SourceOf("text_features"),
        n.KeyPath("text_features"),
        "expected word_vectors or hashed_bag, got '" + text_features + "'");
  }
  T2lOptionFields().CheckRanges(*this, n);
  CheckTransformerRules(*this, n);
}
inline Json T2lOptions::ToJson() const {
  return T2lOptionFields().ToJson(*this);
}

// Reads the `t2l` section (absent keys keep their defaults) and checks it.
inline T2lOptions ReadT2lOptions(const ConfigNode& n) {
  return T2lOptionFields().Read(n);
}

}  // namespace comand::stages
