#pragma once
// Window sets over the motion store (models.md §1.4, architecture.md §1).
//
// A window is Tw = pae.window_length frames (41: 2 s at 20 fps) centred on a
// frame c of a motion of N frames; frames outside [0, N-1] repeat the first
// or last frame. Two sets:
//   train:  centres 0, s, 2s, ... <= N-1 (s = windows.train_stride) of every
//           training-split motion (mirrored copies included);
//   latent: centres c_j = min(20 j + 10, N - 1), j < J = max(1, floor(N/20 +
//   0.5)),
//           of every motion of every split: one latent per second.
// Each record: the motion index, the centre frame and the number of clamped
// (edge-replicated) frames max(0, h - c) + max(0, c + h - (N - 1)), h = Tw/2.

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::stages {

struct WindowSet {
  std::vector<int32_t> motion;   // [N] motion index in the store
  std::vector<int32_t> centre;   // [N] centre frame
  std::vector<int32_t> clamped;  // [N] edge-replicated frames
  int64_t size() const { return static_cast<int64_t>(motion.size()); }
};

// Edge-replicated frames of a window of half-width `half` at `centre` of an
// `n`-frame motion.
int32_t ClampedFrames(int64_t centre, int64_t n, int64_t half);

// Appends the training windows of one motion.
void AddTrainWindows(
    int32_t motion, int64_t n, int stride, int window_length, WindowSet* set);
// Appends the latent windows of one motion (one per second, 20 fps).
void AddLatentWindows(int32_t motion,
                      int64_t n,
                      int window_length,
                      WindowSet* set);
// J = max(1, floor(n/20 + 0.5)): the number of latents of an n-frame motion.
int64_t NumLatents(int64_t n);

// The PAE input of the windows `indices` of `set` (all when empty): the
// motion feature x~ = (x[0:67] - Mean[0:67]) / Std[0:67] (models.md §0),
// channel-major, [indices.size(), 67, Tw] f32 flattened in C order. `features`
// are the motions' [T, 263] rows; `mean`/`std` are [263].
std::vector<float> GatherWindows(
    const std::vector<const RowMatrixXf*>& features,
    const Eigen::VectorXf& mean,
    const Eigen::VectorXf& std,
    const WindowSet& set,
    const std::vector<int64_t>& indices,
    int window_length);
// The same for the feature channels `channels` (indices into the 263 dims,
// each normalised with its Mean/Std): [indices.size(), channels.size(), Tw].
std::vector<float> GatherWindows(
    const std::vector<const RowMatrixXf*>& features,
    const Eigen::VectorXf& mean,
    const Eigen::VectorXf& std,
    const WindowSet& set,
    const std::vector<int64_t>& indices,
    int window_length,
    const std::vector<int>& channels);

constexpr int kMotionFeatureDims = 67;  // models.md §0: root (4) + RIC (63)

}  // namespace comand::stages
