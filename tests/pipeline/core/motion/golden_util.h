#pragma once
// Test helpers for the HumanML3D goldens (golden/README.md): loading the
// shared .npy files as row-major matrices and reporting max abs errors so
// the numbers can be quoted (printed and recorded as test properties).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/npy_io.h"
#include "tests/testing/test_util.h"

namespace comand::motion::testing {

// Path of a file under the shared HumanML3D sample folder.
inline std::string SamplePath(const std::string& relative) {
  return comand::testing::SharedPath("data/humanml3d-sample/" + relative);
}

// Reads a sample .npy of shape (N, ...) as [N, prod(rest)] row-major.
inline RowMatrixXf LoadSampleF32(const std::string& relative) {
  std::vector<int64_t> shape;
  const std::vector<float> v =
      ReadNpyAsFloat(SamplePath(relative), {}, false, &shape);
  const int64_t rows = shape.empty() ? 1 : shape[0];
  const int64_t cols = rows == 0 ? 0 : static_cast<int64_t>(v.size()) / rows;
  return Eigen::Map<const RowMatrixXf>(v.data(), rows, cols);
}
inline RowMatrixXd LoadSampleF64(const std::string& relative) {
  std::vector<int64_t> shape;
  const std::vector<double> v =
      ReadNpyAsDouble(SamplePath(relative), {}, false, &shape);
  const int64_t rows = shape.empty() ? 1 : shape[0];
  const int64_t cols = rows == 0 ? 0 : static_cast<int64_t>(v.size()) / rows;
  return Eigen::Map<const RowMatrixXd>(v.data(), rows, cols);
}

// max |a − b| over columns [begin, end) (all columns when end < 0), in
// float64; NaN anywhere makes it NaN so that a comparison fails.
template <typename A, typename B>
double MaxAbsDiff(const A& a,
                  const B& b,
                  Eigen::Index begin = 0,
                  Eigen::Index end = -1) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  if (end < 0) end = a.cols();
  double m = 0.0;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = begin; c < end; ++c) {
      const double d =
          std::abs(static_cast<double>(a(r, c)) - static_cast<double>(b(r, c)));
      if (std::isnan(d)) return NAN;
      m = std::max(m, d);
    }
  }
  return m;
}

// Prints "[ golden   ] <name>: max abs err <err> (tol <tol>)", records it
// as a test property and checks err <= tol.
inline void ExpectMaxError(const std::string& name, double err, double tol) {
  std::cout << "[ golden   ] " << name << ": max abs err " << err << " (tol "
            << tol << ")" << std::endl;
  ::testing::Test::RecordProperty("max_err_" + name, std::to_string(err));
  EXPECT_LE(err, tol) << name;
}

}  // namespace comand::motion::testing
