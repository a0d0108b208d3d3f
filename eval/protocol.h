#pragma once
// This project's protocol on small data sets (evaluation.md §11.2): the
// R-precision pool, Diversity's pair count and the other per-run settings
// that the evaluate stage derives from the data size and records in the
// `protocol` object of evaluate/metrics.json (architecture.md §4). On a
// HumanML3D-sized test set they reduce to the official protocol (pool 32,
// 300 Diversity pairs).

#include <cstdint>

#include <nlohmann/json.hpp>

namespace comand::eval {

constexpr int64_t kMinSamples = 20;     // below: the evaluation stops
constexpr int64_t kMinBlocks = 10;      // pool 32 needs N >= 320
constexpr int64_t kMmNumSamples = 100;  // mm_num_samples (§11.1)
constexpr int64_t kMmNumRepeats = 30;   // mm_num_repeats
constexpr int64_t kMmNumTimes = 10;     // mm_num_times
constexpr int64_t kReplications = 20;   // replication_times (§5.8)

// R-precision / matching-score pool for N samples in one pass: 32 when
// N >= 32 * 10 = 320 (at least ten blocks), else floor(N / 10) (>= 2 for
// N >= 20). Throws InputError for N < 20.
int64_t PoolSize(int64_t n_samples);

// Diversity pairs: min(300, floor(N / 2)), in place of the official 300 with
// its assertion N > 300. Throws InputError for N < 2.
int64_t DiversityTimes(int64_t n_samples);

// Everything one evaluate run fixes before its replications.
struct ProtocolSettings {
  int64_t n_items = 0;            // test items (evaluation.md §2.3)
  int64_t crops_per_item = 1;     // evaluate.crops_per_item (default 1)
  int64_t n_samples = 0;          // N = n_items * crops_per_item per pass
  int64_t pool = 32;              // PoolSize(N); chance level is k / pool
  int64_t n_blocks = 0;           // floor(N / pool): blocks per pass
  int64_t n_evaluated = 0;        // n_blocks * pool: rows scored per pass
                                  // (drop_last); FID and Diversity use these
  int64_t diversity_times = 300;  // DiversityTimes(N) <= n_evaluated
  int64_t embedding_size = 512;   // evaluator.embedding_size
  // FID's D x D covariances are singular when n_evaluated <= D; FID is then
  // still computed but must be read together with N and D.
  bool fid_singular = false;
  int64_t mm_num_samples = kMmNumSamples;  // min(100, n_items)
  int64_t mm_num_repeats = kMmNumRepeats;  // 30 stochastic generations
  int64_t mm_num_times = kMmNumTimes;      // 10 pairs, redrawn per replication
  int64_t replications = kReplications;    // evaluate.replications
  // Pool 32 and 300 pairs: numbers comparable with published tables as far
  // as the protocol goes (crops_per_item 1 as well).
  bool official = true;

  // The `protocol` object of evaluate/metrics.json: pool, diversity_times,
  // crops_per_item, n_items, embedding_size, plus n_samples, n_evaluated,
  // fid_singular, mm_num_samples, mm_num_repeats, mm_num_times.
  nlohmann::json ToJson() const;
};

// Computes the settings for a run. Throws InputError (source "evaluate",
// naming the key) when n_items * crops_per_item < 20, crops_per_item < 1,
// embedding_size < 1 or replications < 1.
ProtocolSettings ComputeProtocolSettings(int64_t n_items,
                                         int64_t crops_per_item,
                                         int64_t embedding_size,
                                         int64_t replications = kReplications);

}  // namespace comand::eval
