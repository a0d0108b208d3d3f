#pragma once
// The `evaluator` stage (architecture.md §1, evaluation.md §11.3), run inside
// the torch plugin. With `evaluator.weights: FILE` it loads converted weights
// (which must carry a word table: tools/convert_evaluator.py --vocab);
// otherwise it trains the three networks jointly on the train split with the
// contrastive loss (eval/torch/evaluator_train.h), selecting the epoch of the
// lowest validation loss. Outputs:
//   evaluator/weights.h5   the weights file (eval/torch/evaluator_model.h),
//                          with /stats (the normalisation its motions are in)
//                          and /words (its vocabulary)
//   evaluator/train.json   trained (bool); epochs: per epoch {epoch,
//                          steps, train_loss, val_loss}; kept_epoch;
//                          val_loss = best_val_loss (the kept model's, null
//                          without validation clips); val_r_precision
//                          [top1, top2, top3] of the kept model on the val
//                          clips in blocks of val_pool = min(32, n); sizes,
//                          parameters, train_clips, val_clips,
//                          skipped_clips, words, steps. With `weights`:
//                          trained false, weights (the file), sizes,
//                          parameters, empty epochs, kept_epoch null.

#include "pipeline/engine/stage.h"

namespace comand::eval_torch {

StageReport RunEvaluatorStage(const RunContext& context);

}  // namespace comand::eval_torch
