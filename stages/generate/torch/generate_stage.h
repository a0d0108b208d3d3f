#pragma once
// clang-format off
// The `generate` stage (architecture.md §1, §4; models.md §4–5;
// evaluation.md §11.1): fills the generation cache (stages/generate/
// generation_cache.h) with the motions the evaluation protocol can draw.
//
// Keys: each caption of each test item (stages/evaluate/test_items.h) at
// both crop lengths L' of the item. For a key, T2L predicts J =
// NumLatents(L'+1) normalised latents from the caption; L2M decodes them to
// L'+1 frames of the 67-d feature, which are un-normalised with the store's
// Mean/Std and recovered to joints (recover_from_ric). Variants:
//   comand             T2L → L2M
//   comand_matched     each latent replaced by its nearest training latent
//                      (FLANN or exact, generate.match_*) before L2M
//   comand_matched_mm  the multimodality set: min(mm_num_samples, items)
//                      test items drawn once with the seed, one caption and
//                      L' = 4⌊L/4⌋ each, mm_num_repeats stochastic matches
//                      (one of the match_k nearest per latent, drawn from
//                      (seed, key, repeat, latent)), keyed by repeat r
// Outputs in generate/:
//   cache.h5      joints [L'+1, 66] per key and variant
//   matcher.h5    the matching database and index settings
//                 (stages/matching/latent_matcher.h)
//   report.json   key counts, database size, latents per key
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::torch_stages {

StageReport RunGenerateStage(const RunContext& context);

}  // namespace comand::torch_stages
