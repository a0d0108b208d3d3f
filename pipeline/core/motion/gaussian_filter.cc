#include "pipeline/core/motion/gaussian_filter.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace comand::motion {

std::vector<double> GaussianKernel1d(double sigma, int radius) {
  CHECK_GT(sigma, 0.0);
  CHECK_GE(radius, 0);
  // scipy evaluates (-0.5 / sigma²) · x² with an integer x².
  const double c = -0.5 / (sigma * sigma);
  std::vector<double> w(2 * radius + 1);
  double sum = 0.0;
  for (int x = -radius; x <= radius; ++x) {
    w[x + radius] = std::exp(c * static_cast<double>(x * x));
    sum += w[x + radius];
  }
  for (double& v : w) v /= sum;
  return w;
}

RowMatrixXd GaussianFilter1d(const RowMatrixXd& input,
                             double sigma,
                             double truncate) {
  CHECK_GT(sigma, 0.0);
  const int radius = static_cast<int>(truncate * sigma + 0.5);
  const std::vector<double> w = GaussianKernel1d(sigma, radius);
  const double* center = w.data() + radius;
  const Eigen::Index n = input.rows();
  RowMatrixXd out(n, input.cols());
  if (n == 0) return out;
  // One column at a time through a border-extended line buffer, like
  // scipy's NI_Correlate1D. Its symmetric-kernel loop adds the pairs
  // (x[i-j] + x[i+j]) · w[j] from the outermost tap inwards; running that
  // loop outside the loop over i keeps each output's summation order (and
  // bits) while letting the outputs proceed in parallel (SIMD).
  std::vector<double> line(n + 2 * radius);
  std::vector<double> acc(n);
  for (Eigen::Index c = 0; c < input.cols(); ++c) {
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(line.size()); ++i) {
      const Eigen::Index src = std::clamp<Eigen::Index>(i - radius, 0, n - 1);
      line[i] = input(src, c);
    }
    const double* x = line.data() + radius;
    for (Eigen::Index i = 0; i < n; ++i) acc[i] = x[i] * center[0];
    for (int j = radius; j > 0; --j) {
      const double wj = center[j];
      for (Eigen::Index i = 0; i < n; ++i) acc[i] += (x[i - j] + x[i + j]) * wj;
    }
    for (Eigen::Index i = 0; i < n; ++i) out(i, c) = acc[i];
  }
  return out;
}

}  // namespace comand::motion
