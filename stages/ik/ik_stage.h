#pragma once
// The `ik` stage (architecture.md §1, issue #6): fits the target skeleton's
// joint rotations to every generated motion of generate/cache.h5 (Ceres, or
// the analytic HumanML3D IK with `ik.method: analytic`; options in
// ik/ik_options.h) and writes their 263-d features, the representation's
// processing of the fitted skeleton's FK positions:
//   ik/cache.h5     the generation cache layout (generation_cache.h), width
//                   263: per key L' feature rows for L'+1 generated frames
//   ik/report.json  per variant: motions, mean and max MPJPE of the fit
//                   (mm), mean iterations, unconverged fits
// Motions are fitted in parallel (OpenMP over motions, one Ceres thread
// each); results do not depend on the thread count.

#include "pipeline/engine/stage.h"

namespace comand::stage::ik {

// Inputs: generate. Options: the `ik` section (ik/ik_options.h).
StageSpec Spec();
StageReport Run(const RunContext& context);

}  // namespace comand::stage::ik
