#include "pipeline/core/mocap/resample.h"

#include <cmath>

#include <glog/logging.h>

namespace comand::mocap {
namespace {

// Slack for the floating-point products below: a source index that lands
// within it of a whole number is that number (1.5 · k is exact, but a general
// ratio such as 25/20 · k may not be).
constexpr double kIndexSlack = 1e-9;

}  // namespace

double FpsFromFrameTime(double frame_time) {
  const double fps = 1.0 / frame_time;
  const double whole = std::round(fps);
  if (whole >= 1.0 && std::abs(fps - whole) <= 1e-4 * whole) return whole;
  return fps;
}

int ResampledFrameCount(int num_frames, double source_fps, double target_fps) {
  CHECK_GE(num_frames, 1);
  CHECK_GT(source_fps, 0.0);
  CHECK_GT(target_fps, 0.0);
  const double last = (num_frames - 1) * target_fps / source_fps;
  return static_cast<int>(std::floor(last + kIndexSlack)) + 1;
}

RowMatrixXd ResampleLinear(const RowMatrixXd& frames,
                           double source_fps,
                           double target_fps) {
  const int n = static_cast<int>(frames.rows());
  const int m = ResampledFrameCount(n, source_fps, target_fps);
  const double step = source_fps / target_fps;
  RowMatrixXd out(m, frames.cols());
  for (int k = 0; k < m; ++k) {
    const double s = k * step;
    int i0 = static_cast<int>(std::floor(s + kIndexSlack));
    double alpha = s - i0;
    if (std::abs(alpha) <= kIndexSlack || i0 >= n - 1) {
      // Coincident with a source frame (or the last one): copy, no blend.
      out.row(k) = frames.row(std::min(i0, n - 1));
      continue;
    }
    out.row(k) = (1.0 - alpha) * frames.row(i0) + alpha * frames.row(i0 + 1);
  }
  return out;
}

}  // namespace comand::mocap
