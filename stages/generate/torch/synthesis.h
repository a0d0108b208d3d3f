#pragma once
// Synthesis from a run's trained models (architecture.md §2 `comand
// generate` / `comand compose`, models.md §6 "Synthesis"): latents → one L2M
// decode → joint positions. The generate stage uses LatentsToJoints too.

#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>

#include "pipeline/core/eigen_types.h"
#include "pipeline/engine/torch_plugin_api.h"
#include "stages/ingest/motion_store.h"
#include "stages/l2m/torch/l2m_model.h"

namespace comand::torch_stages {

// Joint positions [T, 66] of normalised 67-d motion features [T, 67] (the
// L2M output): un-normalised with the store's mean/std, padded to 263 and
// recovered (motion::RecoverFromRic). `source` names the motion in errors.
RowMatrixXf MotionFeaturesToJoints(const RowMatrixXf& normalised,
                                   const stages::MotionStore& store,
                                   const std::string& source);

// Joint positions [frames, 66] of normalised latents [J, 3C]: one L2M decode
// of `frames` frames on `device`, the 67-d rows un-normalised with the
// store's mean/std, padded to 263 and recovered (motion::RecoverFromRic).
// `source` names the motion in errors.
RowMatrixXf LatentsToJoints(L2mModel& model,
                            const RowMatrixXf& latents,
                            int64_t frames,
                            const stages::MotionStore& store,
                            const torch::Device& device,
                            const std::string& source);

// The normalised latents [J, 3C] of a request: for `text`, the T2L
// prediction with J = round half up of `seconds` (optionally matched); for
// `timeline`, one latent per second (a cluster segment of s seconds repeats
// one member latent drawn uniformly with std::mt19937_64 seeded from
// (seed, segment index), see SegmentSeed; blank → the blank latent; text →
// T2L with J = s, optionally matched). Then decodes 20·J frames and returns
// the joints [20·J, 66]. Throws InputError naming the file or option.
RowMatrixXf Synthesize(const SynthesisRequest& request);

// The seed of the member draw of timeline segment `segment`.
uint64_t SegmentSeed(uint64_t seed, int segment);

// The member latent row a cluster segment repeats: members[i] with i drawn
// by std::mt19937_64(SegmentSeed(seed, segment)). `members` is not empty.
int32_t DrawSegmentMember(const std::vector<int32_t>& members,
                          uint64_t seed,
                          int segment);

}  // namespace comand::torch_stages
