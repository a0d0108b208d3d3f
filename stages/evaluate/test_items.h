#pragma once
// The evaluation's test items and their random draws (evaluation.md §2.3,
// §5.1, §11.2), torch-free so they are tested and reused without libtorch.
//
// Items. From the motions of one split: a motion with fewer than 40 or with
// 200 or more feature rows is dropped. Each caption with a non-zero
// start/end span becomes an item of its own, the rows
// [int(start·20), int(end·20)) of the motion, kept when that crop also has
// 40–199 rows. The whole motion is one item when at least one of its
// captions spans it (start = end = 0); that item carries those captions.
//
// Draws. A pass visits the items in a seeded shuffle, each item
// `crops_per_item` times. Each visit draws, in this order: a caption
// uniformly, "double" with probability 1/3 (the reference's coin over
// [single, single, double]), the crop length L' = 4⌊L/4⌋ (single) or
// 4(⌊L/4⌋ − 1) (double), and the start uniformly in [0, L − L']. Draws come
// from one std::mt19937_64 per pass, seeded by (seed, replication, pass),
// so a replication's passes are reproducible and independent of threads.

#include <cstdint>
#include <string>
#include <vector>

#include "stages/ingest/motion_store.h"

namespace comand::evaluate {

constexpr int kMinItemFrames = 40;   // shorter motions/crops are dropped
constexpr int kMaxItemFrames = 200;  // exclusive: 200 or more are dropped
constexpr int kUnitLength = 4;       // L' is a multiple of this

struct TestItem {
  int motion = 0;             // index into the store
  int first_row = 0;          // the item's rows in the motion's features
  int num_rows = 0;           // L, in [40, 200)
  std::vector<int> captions;  // indices into the motion's captions
};

// The items of `split` in store order (see the file comment). `dropped`,
// when non-null, receives the number of motions and caption spans dropped
// for their length.
std::vector<TestItem> BuildTestItems(const stages::MotionStore& store,
                                     stages::Split split,
                                     int64_t* dropped = nullptr);

struct ItemDraw {
  int item = 0;     // index into the items
  int caption = 0;  // index into the motion's captions
  int length = 0;   // L', a multiple of 4 in [36, 196]
  int start = 0;    // first row of the crop within the item
};

// One pass: items.size() · crops_per_item draws in shuffled order.
std::vector<ItemDraw> DrawPass(const std::vector<TestItem>& items,
                               int crops_per_item,
                               uint64_t seed,
                               int replication,
                               int pass);

// The two crop lengths an item of L rows can take: {4⌊L/4⌋, 4(⌊L/4⌋ − 1)}
// (the keys the generation cache holds, evaluation.md §11.1).
std::vector<int> CropLengths(int num_rows);

}  // namespace comand::evaluate
