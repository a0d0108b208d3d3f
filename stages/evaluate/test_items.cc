#include "stages/evaluate/test_items.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <glog/logging.h>

namespace comand::evaluate {
namespace {

constexpr double kFps = 20.0;

bool Keep(int rows) { return rows >= kMinItemFrames && rows < kMaxItemFrames; }

// Uniform integer in [0, n) from the 64-bit stream (no modulo bias worth
// noting for n < 2^32; fixed so the draws never depend on the library's
// distribution implementation).
int Uniform(std::mt19937_64* rng, int n) {
  return static_cast<int>((*rng)() % static_cast<uint64_t>(n));
}

}  // namespace

std::vector<TestItem> BuildTestItems(const stages::MotionStore& store,
                                     stages::Split split,
                                     int64_t* dropped) {
  std::vector<TestItem> items;
  int64_t n_dropped = 0;
  for (int m : store.IndicesOf(split)) {
    const stages::MotionRecord& rec = store.motions[m];
    const int rows = static_cast<int>(rec.features.rows());
    if (!Keep(rows)) {
      ++n_dropped;
      continue;
    }
    TestItem whole;
    whole.motion = m;
    whole.num_rows = rows;
    for (size_t c = 0; c < rec.captions.size(); ++c) {
      const stages::StoredCaption& cap = rec.captions[c];
      if (cap.start == 0.0f && cap.end == 0.0f) {
        whole.captions.push_back(static_cast<int>(c));
        continue;
      }
      // int(from·20) : int(to·20), clipped to the motion as numpy slicing.
      const int a = std::clamp(static_cast<int>(cap.start * kFps), 0, rows);
      const int b = std::clamp(static_cast<int>(cap.end * kFps), 0, rows);
      if (!Keep(b - a)) {
        ++n_dropped;
        continue;
      }
      TestItem span;
      span.motion = m;
      span.first_row = a;
      span.num_rows = b - a;
      span.captions = {static_cast<int>(c)};
      items.push_back(span);
    }
    if (!whole.captions.empty()) items.push_back(whole);
  }
  // Whole-motion items were appended after their spans; order by motion,
  // then first row, so the list reads in store order.
  std::stable_sort(
      items.begin(), items.end(), [](const auto& x, const auto& y) {
        return x.motion != y.motion ? x.motion < y.motion
                                    : x.first_row < y.first_row;
      });
  if (dropped != nullptr) *dropped = n_dropped;
  return items;
}

std::vector<int> CropLengths(int num_rows) {
  const int units = num_rows / kUnitLength;
  return {units * kUnitLength, (units - 1) * kUnitLength};
}

std::vector<ItemDraw> DrawPass(const std::vector<TestItem>& items,
                               int crops_per_item,
                               uint64_t seed,
                               int replication,
                               int pass) {
  CHECK_GE(crops_per_item, 1);
  // One stream per (seed, replication, pass): seed_seq mixes the three.
  std::seed_seq seq{static_cast<uint32_t>(seed),
                    static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(replication),
                    static_cast<uint32_t>(pass)};
  std::mt19937_64 rng(seq);
  std::vector<int> order(items.size() * crops_per_item);
  for (size_t i = 0; i < order.size(); ++i)
    order[i] = static_cast<int>(i % items.size());
  // Fisher–Yates from the top with the stream above (not std::shuffle,
  // whose draws differ between standard libraries).
  for (size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[Uniform(&rng, static_cast<int>(i))]);
  std::vector<ItemDraw> draws;
  draws.reserve(order.size());
  for (int idx : order) {
    const TestItem& item = items[idx];
    ItemDraw d;
    d.item = idx;
    d.caption =
        item.captions[Uniform(&rng, static_cast<int>(item.captions.size()))];
    const bool is_double = Uniform(&rng, 3) == 2;
    const std::vector<int> lengths = CropLengths(item.num_rows);
    d.length = is_double ? lengths[1] : lengths[0];
    d.start = Uniform(&rng, item.num_rows - d.length + 1);
    draws.push_back(d);
  }
  return draws;
}

}  // namespace comand::evaluate
