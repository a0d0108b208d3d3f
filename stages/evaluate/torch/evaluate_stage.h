#pragma once
// clang-format off
// The `evaluate` stage (architecture.md §1, §4; evaluation.md §5, §11), run
// inside the torch plugin: the Table 3 metrics with 20 replications.
//
// Per replication r (seeded by the run's seed and r, so a run repeats
// exactly at a fixed thread count):
//   pass A  the test items (stages/evaluate/test_items.h) drawn in a
//           shuffled order with caption, crop length L' and offset; the
//           first n_evaluated = ⌊N/pool⌋·pool draws are kept (drop_last).
//           Real row: R-precision top-1/2/3 and matching score over blocks
//           of `pool` rows, Diversity over `diversity_times` seeded pairs.
//   pass B  an independent draw of the same items: the ground-truth FID
//           statistics, shared by every row. FID(Real) = FID(B, A).
// The method rows `comand` and `comand_matched` read the motion of each
// pass-A draw from the generation cache after IK (ik/cache.h5,
// stages/generate/generation_cache.h) by (caption, L') and are scored with
// pass A's texts, pass B's statistics and the same Diversity pairs.
// MultiModality: `comand_matched` from the stochastic-matching set
// (comand_matched_mm, embedded once; each replication redraws the 10
// pairs); `comand` is deterministic and reports 0 with "deterministic".
// The pool, Diversity pairs and the other small-data settings come from
// eval/protocol.h and are recorded under `protocol`.
//
// Motions enter the evaluator normalised with the evaluator's statistics
// (the weights file's /stats; the dataset's Mean/Std when it has none) and
// zero-padded to 196 frames; captions as the word table of the weights.
// Outputs in evaluate/:
//   metrics.json  replications, protocol, and per row (real, comand,
//                 comand_matched; the methods also multimodality):
//                 r_precision [3], fid, diversity, matching_score, each with
//                 a _ci twin (1.96·std/√replications), plus per_replication
//                 values
//   table3.md     the table in the paper's layout (stages/evaluate/table3.h)
// clang-format on

#include "pipeline/engine/stage.h"

namespace comand::eval_torch {

StageReport RunEvaluateStage(const RunContext& context);

}  // namespace comand::eval_torch
