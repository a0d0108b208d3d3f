#pragma once
// clang-format off
// The generation cache (architecture.md §1, §4; evaluation.md §11.1): the
// motions the `generate` stage makes for every key the evaluation protocol
// can draw, and the 263-d features the `ik` stage adds to them. One HDF5
// file per stage, the same layout, one group per variant:
//
//   /<variant>/caption  [K] str   the caption text of key k
//   /<variant>/length   [K] i32   L', the crop length (feature rows)
//   /<variant>/repeat   [K] i32   r of a stochastic draw (multimodality),
//                                 -1 for the deterministic entry
//   /<variant>/offset   [K+1] i64 key k owns rows [offset[k], offset[k+1])
//   /<variant>/rows     [R, W] f32 generate/cache.h5: joints, W = 66,
//                                 L'+1 frames per key (metres, Y up);
//                                 ik/cache.h5: features, W = 263, L' rows
//   attribute "width" on "/" : "66" or "263"
//
// Variants: `comand` (T2L → L2M), `comand_matched` (each predicted latent
// replaced by its nearest training latent) and `comand_matched_mm` (the
// stochastic matching draws r = 0..29 of the multimodality set). Identical
// captions of different items share entries.
// clang-format on

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::generate {

// The variants, in file order.
constexpr const char* kVariantPlain = "comand";
constexpr const char* kVariantMatched = "comand_matched";
constexpr const char* kVariantMultimodal = "comand_matched_mm";

struct CacheKey {
  std::string caption;
  int length = 0;   // L'
  int repeat = -1;  // r, or -1
  bool operator<(const CacheKey& o) const {
    return std::tie(caption, length, repeat) <
           std::tie(o.caption, o.length, o.repeat);
  }
};

// One variant: keys and their row blocks.
struct CacheVariant {
  std::vector<CacheKey> keys;
  std::vector<RowMatrixXf> rows;  // rows[k]: [L'+1, 66] or [L', 263]

  // Index of `key`, or -1.
  int64_t Find(const CacheKey& key) const;
  // rows of `key`; throws InputError naming `source`, the variant and the
  // key when it is missing.
  const RowMatrixXf& At(const CacheKey& key,
                        const std::string& source,
                        const std::string& variant) const;
  void Add(CacheKey key, RowMatrixXf rows);

 private:
  mutable std::map<CacheKey, int64_t> index_;
  mutable bool indexed_ = false;
};

struct GenerationCache {
  int width = 0;  // 66 or 263
  std::map<std::string, CacheVariant> variants;
};

// Writes atomically; every block must have `cache.width` columns.
void WriteGenerationCache(const std::string& path,
                          const GenerationCache& cache);
// Reads and checks the layout (InputError naming the file and dataset).
GenerationCache ReadGenerationCache(const std::string& path);

}  // namespace comand::generate
