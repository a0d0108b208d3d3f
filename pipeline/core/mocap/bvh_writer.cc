#include "pipeline/core/mocap/bvh_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::mocap {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Fixed-point text via std::to_chars: independent of the C locale, which
// could otherwise turn the decimal point into a comma.
void AppendNumber(double value, int precision, std::string* out) {
  // Values that round to zero print as "0.000000", not "-0.000000".
  if (std::abs(value) < 0.5 * std::pow(10.0, -precision)) value = 0.0;
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer,
                                       buffer + sizeof(buffer),
                                       value,
                                       std::chars_format::fixed,
                                       precision);
  CHECK(ec == std::errc()) << "value " << value << " does not fit";
  out->append(buffer, ptr);
}

void AppendVector(const Eigen::Vector3d& v, int precision, std::string* out) {
  for (int k = 0; k < 3; ++k) {
    out->push_back(' ');
    AppendNumber(v[k], precision, out);
  }
}

std::vector<std::vector<int>> Children() {
  std::vector<std::vector<int>> children(motion::kNumJoints);
  for (int j = 1; j < motion::kNumJoints; ++j)
    children[motion::kParents[j]].push_back(j);
  return children;
}

// Appends joint j and its subtree to the HIERARCHY text; `order` collects the
// joints in the order their channels appear in a frame.
void AppendJoint(int j,
                 int depth,
                 const std::vector<std::vector<int>>& children,
                 const RowMatrixXd& offsets,
                 const BvhWriteOptions& options,
                 std::string* out,
                 std::vector<int>* order) {
  const std::string indent(2 * depth, ' ');
  order->push_back(j);
  *out +=
      indent + (j == 0 ? "ROOT " : "JOINT ") + motion::kJointNames[j] + "\n";
  *out += indent + "{\n" + indent + "  OFFSET";
  const Eigen::Vector3d offset =
      j == 0 ? Eigen::Vector3d::Zero()
             : Eigen::Vector3d(offsets.row(j).transpose() * options.scale);
  AppendVector(offset, options.precision, out);
  *out += "\n" + indent +
          (j == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation "
                    "Xrotation Yrotation\n"
                  : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (int child : children[j]) {
    AppendJoint(child, depth + 1, children, offsets, options, out, order);
  }
  if (children[j].empty()) {
    *out += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET";
    AppendVector(0.5 * offset, options.precision, out);
    *out += "\n" + indent + "  }\n";
  }
  *out += indent + "}\n";
}

}  // namespace

Eigen::Vector3d RotationToEulerZxy(const Eigen::Matrix3d& r) {
  // Rz(a)·Rx(b)·Ry(c) has r(2,1) = sin b, r(0,1) = -sin a cos b,
  // r(1,1) = cos a cos b, r(2,0) = -cos b sin c, r(2,2) = cos b cos c.
  const double sb = std::clamp(r(2, 1), -1.0, 1.0);
  const double b = std::asin(sb);
  double a = 0.0, c = 0.0;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-r(0, 1), r(1, 1));
    c = std::atan2(-r(2, 0), r(2, 2));
  } else {
    // cos b = 0: only a ± c is defined; with c = 0, r(1,0) = sin a and
    // r(0,0) = cos a.
    a = std::atan2(r(1, 0), r(0, 0));
  }
  return Eigen::Vector3d(a, b, c) * kRadToDeg;
}

std::string FormatHumanMl3dBvh(const RowMatrixXd& offsets,
                               const RowMatrixXd& root_positions,
                               const RowMatrixXd& local_rotations,
                               const BvhWriteOptions& options) {
  CHECK_EQ(offsets.rows(), motion::kNumJoints);
  CHECK_EQ(offsets.cols(), 3);
  CHECK_GE(root_positions.rows(), 1);
  CHECK_EQ(root_positions.cols(), 3);
  CHECK_EQ(local_rotations.rows(), root_positions.rows());
  CHECK_EQ(local_rotations.cols(), 9 * motion::kNumJoints);
  CHECK_GT(options.fps, 0.0);
  CHECK_GE(options.precision, 0);

  std::string out = "HIERARCHY\n";
  std::vector<int> order;
  AppendJoint(0, 0, Children(), offsets, options, &out, &order);
  out += "MOTION\nFrames: " + std::to_string(root_positions.rows()) +
         "\nFrame Time: ";
  AppendNumber(1.0 / options.fps, 8, &out);
  out += "\n";
  // About 10 bytes per value, 69 values per frame.
  out.reserve(out.size() + static_cast<size_t>(root_positions.rows()) * 700);
  for (Eigen::Index t = 0; t < root_positions.rows(); ++t) {
    std::string line;
    AppendVector(root_positions.row(t).transpose() * options.scale,
                 options.precision,
                 &line);
    for (int j : order) {
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>
          rotation(local_rotations.row(t).data() + 9 * j);
      AppendVector(RotationToEulerZxy(rotation), options.precision, &line);
    }
    out.append(line, 1, std::string::npos);  // drop the leading blank
    out += "\n";
  }
  return out;
}

void WriteHumanMl3dBvh(const std::string& path,
                       const RowMatrixXd& offsets,
                       const RowMatrixXd& root_positions,
                       const RowMatrixXd& local_rotations,
                       const BvhWriteOptions& options) {
  WriteFileAtomic(
      path,
      FormatHumanMl3dBvh(offsets, root_positions, local_rotations, options));
}

}  // namespace comand::mocap
