#include "stages/windows/windows.h"

#include <algorithm>

#include <glog/logging.h>

#include "pipeline/core/frame_rate.h"

namespace comand::stages {

int32_t ClampedFrames(int64_t centre, int64_t n, int64_t half) {
  return static_cast<int32_t>(std::max<int64_t>(0, half - centre) +
                              std::max<int64_t>(0, centre + half - (n - 1)));
}

void AddTrainWindows(
    int32_t motion, int64_t n, int stride, int window_length, WindowSet* set) {
  CHECK_GT(stride, 0);
  const int64_t half = window_length / 2;
  for (int64_t c = 0; c <= n - 1; c += stride) {
    set->motion.push_back(motion);
    set->centre.push_back(static_cast<int32_t>(c));
    set->clamped.push_back(ClampedFrames(c, n, half));
  }
}

int64_t NumLatents(int64_t n) {
  return std::max<int64_t>(1,
                           (2 * n + kFramesPerSecond) / (2 * kFramesPerSecond));
}

void AddLatentWindows(int32_t motion,
                      int64_t n,
                      int window_length,
                      WindowSet* set) {
  const int64_t half = window_length / 2;
  const int64_t j_count = NumLatents(n);
  for (int64_t j = 0; j < j_count; ++j) {
    const int64_t c =
        std::min<int64_t>(kFramesPerSecond * j + kFramesPerSecond / 2, n - 1);
    set->motion.push_back(motion);
    set->centre.push_back(static_cast<int32_t>(c));
    set->clamped.push_back(ClampedFrames(c, n, half));
  }
}

std::vector<float> GatherWindows(
    const std::vector<const RowMatrixXf*>& features,
    const Eigen::VectorXf& mean,
    const Eigen::VectorXf& std,
    const WindowSet& set,
    const std::vector<int64_t>& indices,
    int window_length) {
  std::vector<int> channels(kMotionFeatureDims);
  for (int c = 0; c < kMotionFeatureDims; ++c) channels[c] = c;
  return GatherWindows(
      features, mean, std, set, indices, window_length, channels);
}

std::vector<float> GatherWindows(
    const std::vector<const RowMatrixXf*>& features,
    const Eigen::VectorXf& mean,
    const Eigen::VectorXf& std,
    const WindowSet& set,
    const std::vector<int64_t>& indices,
    int window_length,
    const std::vector<int>& channels) {
  const int64_t count =
      indices.empty() ? set.size() : static_cast<int64_t>(indices.size());
  const int64_t half = window_length / 2;
  const int64_t d = static_cast<int64_t>(channels.size());
  std::vector<float> out(static_cast<size_t>(count) * d * window_length);
  for (int64_t w = 0; w < count; ++w) {
    const int64_t i = indices.empty() ? w : indices[w];
    const RowMatrixXf& f = *features[set.motion[i]];
    const int64_t n = f.rows();
    float* dst = out.data() + w * d * window_length;
    for (int64_t k = 0; k < window_length; ++k) {
      const int64_t frame =
          std::clamp<int64_t>(set.centre[i] - half + k, 0, n - 1);
      for (int64_t j = 0; j < d; ++j) {
        const int c = channels[j];
        dst[j * window_length + k] = (f(frame, c) - mean[c]) / std[c];
      }
    }
  }
  return out;
}

}  // namespace comand::stages
