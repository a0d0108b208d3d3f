#pragma once
// The 1-D Gaussian filter that smooths the IK forward vectors
// (humanml3d-format.md §6.6), matching scipy.ndimage.gaussian_filter1d with
// axis=0 and mode="nearest" in float64.

#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::motion {

// Normalised Gaussian weights exp(−x²/(2σ²)) for x = −radius..radius
// (2·radius + 1 taps, summing to 1), as scipy's _gaussian_kernel1d.
std::vector<double> GaussianKernel1d(double sigma, int radius);

// Filters every column of `input` [N, D] along axis 0 (rows = time) with a
// Gaussian of standard deviation `sigma` (in rows) truncated at
// radius = int(truncate·σ + 0.5) rows; σ = 20, truncate 4 gives 161 taps.
// Border mode "nearest": rows before 0 repeat row 0, rows after N−1 repeat
// row N−1, so inputs shorter than the kernel are fine. Returns [N, D] float64.
// CHECK-fails for sigma <= 0 (a caller bug, not input).
RowMatrixXd GaussianFilter1d(const RowMatrixXd& input,
                             double sigma,
                             double truncate = 4.0);

}  // namespace comand::motion
