#pragma once
// Multi-action scoring inside the `evaluate` stage: an automatic
// counterpart of the paper's Table 2 user study (eval/multiaction.h for the
// figures, eval/torch/action_classifier.h for the classifier).
//
//  1. Classifier: trained on the training-split windows of windows/windows.h5
//     (/train, capped at kMaxTrainWindows drawn with the seed) whose motion
//     has a content/action label; held-out accuracy on the one-per-second
//     windows of the val and test motions.
//  2. Actions: DominantActions over clusters/clusters.h5 (members' labels),
//     restricted to labels the classifier knows; named from
//     clusters/report.json.
//  3. For 2 and 3 actions per sequence, `sequences` ordered draws of
//     distinct actions. COMAND: each action one cluster segment of 3 s (the
//     segment repeats one member latent, drawn as `comand compose` draws
//     it, stages/generate/torch/synthesis.h), one L2M decode of the whole
//     sequence. Baseline: per action a real clip (a member window of the
//     cluster whose motion carries the action's label, preferring val/test
//     motions the classifier did not train on, then motions long enough not to
//     need edge frames) of 3 s + 0.5 s, the clips' 67-d features cross-faded
//     linearly over 0.5 s at each boundary. Both are recovered to joints the
//     same way (RecoverFromRic).
//  4. Per segment the classifier reads the 2 s window at the segment's
//     centre; segment accuracy = share of segments read as their action;
//     sequence accuracy = share of sequences with every segment right;
//     transition jerk = mean near-boundary jerk / mean within-segment jerk
//     (ratio of the means over all sequences); foot skating = mean contact
//     speed over sequences.
// Outputs in evaluate/: multiaction.json (classifier, actions, settings[]
// with `comand` and `crossfade` rows) and multiaction.md (the table,
// stages/evaluate/multiaction_table.h). When
// the data has no labels or fewer than two actions qualify, the file says
// why under "skipped" and the settings are empty.

#include "pipeline/core/json_io.h"
#include "pipeline/engine/stage.h"
#include "stages/evaluate/evaluate_options.h"
#include "stages/ingest/motion_store.h"

namespace comand::eval_torch {

constexpr int64_t kMaxTrainWindows = 20000;

// Runs the scoring and writes the two files into context.stage_dir; returns
// the figures for the stage summary.
Json RunMultiAction(const RunContext& context,
                    const evaluate::MultiActionOptions& options,
                    const stages::MotionStore& store);

}  // namespace comand::eval_torch
