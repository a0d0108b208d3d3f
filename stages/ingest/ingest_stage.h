#pragma once
// The `ingest` stage (architecture.md §1, §5): a HumanML3D folder, a BVH
// mocap folder or the built-in synthetic generator -> the motion store
// `ingest/motions.h5` (layout in stages/ingest/motion_store.h).
//
// Items load in parallel (OpenMP over files or clips) and are assembled in
// index order, so the store is identical for any thread count. A bad item is
// skipped with a warning naming its file and the problem, and counted by
// reason in stage.json's summary; the stage fails when more than
// ingest.max_skipped_fraction of the items are skipped.

#include "pipeline/engine/stage.h"

namespace comand::stage::ingest {

// No inputs; options: the `ingest` section (stages/ingest/ingest_options.h).
StageSpec Spec();
StageReport Run(const RunContext& context);

}  // namespace comand::stage::ingest
