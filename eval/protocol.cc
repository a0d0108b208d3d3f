#include "eval/protocol.h"

#include <algorithm>
#include <string>

#include "eval/metrics.h"
#include "pipeline/core/error.h"

namespace comand::eval {

int64_t PoolSize(int64_t n_samples) {
  if (n_samples < kMinSamples) {
    throw InputError("evaluate",
                     "n_samples",
                     "R-precision needs at least " +
                         std::to_string(kMinSamples) +
                         " samples per pass (pools of at least 2 in ten "
                         "blocks), got " +
                         std::to_string(n_samples));
  }
  if (n_samples >= kEvalPool * kMinBlocks) return kEvalPool;
  return std::max<int64_t>(2, n_samples / kMinBlocks);
}

int64_t DiversityTimes(int64_t n_samples) {
  if (n_samples < 2) {
    throw InputError(
        "evaluate",
        "n_samples",
        "Diversity needs at least 2 samples, got " + std::to_string(n_samples));
  }
  return std::min<int64_t>(kDiversityTimes, n_samples / 2);
}

ProtocolSettings ComputeProtocolSettings(int64_t n_items,
                                         int64_t crops_per_item,
                                         int64_t embedding_size,
                                         int64_t replications) {
  if (crops_per_item < 1) {
    throw InputError("evaluate",
                     "evaluate.crops_per_item",
                     "must be >= 1, got " + std::to_string(crops_per_item));
  }
  if (embedding_size < 1) {
    throw InputError("evaluate",
                     "evaluator.embedding_size",
                     "must be >= 1, got " + std::to_string(embedding_size));
  }
  if (replications < 1) {
    throw InputError("evaluate",
                     "evaluate.replications",
                     "must be >= 1, got " + std::to_string(replications));
  }
  if (n_items < 0) {
    throw InputError(
        "evaluate", "n_items", "must be >= 0, got " + std::to_string(n_items));
  }
  ProtocolSettings p;
  p.n_items = n_items;
  p.crops_per_item = crops_per_item;
  p.n_samples = n_items * crops_per_item;
  p.pool = PoolSize(p.n_samples);
  p.n_blocks = p.n_samples / p.pool;
  p.n_evaluated = p.n_blocks * p.pool;
  // n_evaluated >= N - pool + 1 >= N / 2 >= diversity_times (pool 32 needs
  // N >= 320, else pool <= N / 10): the draws without replacement always
  // fit in the evaluated rows.
  p.diversity_times = DiversityTimes(p.n_samples);
  p.embedding_size = embedding_size;
  p.fid_singular = p.n_evaluated <= embedding_size;
  p.mm_num_samples = std::min(kMmNumSamples, n_items);
  p.replications = replications;
  p.official = p.pool == kEvalPool && p.diversity_times == kDiversityTimes &&
               crops_per_item == 1;
  return p;
}

nlohmann::json ProtocolSettings::ToJson() const {
  return nlohmann::json{{"pool", pool},
                        {"diversity_times", diversity_times},
                        {"crops_per_item", crops_per_item},
                        {"n_items", n_items},
                        {"embedding_size", embedding_size},
                        {"n_samples", n_samples},
                        {"n_evaluated", n_evaluated},
                        {"fid_singular", fid_singular},
                        {"mm_num_samples", mm_num_samples},
                        {"mm_num_repeats", mm_num_repeats},
                        {"mm_num_times", mm_num_times}};
}

}  // namespace comand::eval
