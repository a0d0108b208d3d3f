// `comand ik` (architecture.md §2): joint positions (T, 22, 3) → the fitted
// target-skeleton motion → its 263-d features (T − 1, 263) f32, or the
// fitted motion as BVH when --out ends in .bvh.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "ik/bvh_export.h"
#include "ik/solver.h"
#include "pipeline/cli/commands.h"
#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/npy_io.h"

namespace comand {
namespace {

struct IkArgs {
  std::string in, out;
  std::string method = "ceres";
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Huge (finite) coordinates overflow in the fit: the command fails, naming
// its input, instead of writing non-finite features.
void CheckFiniteFeatures(const std::string& source, const RowMatrixXf& f) {
  for (Eigen::Index r = 0; r < f.rows(); ++r) {
    for (Eigen::Index c = 0; c < f.cols(); ++c) {
      if (std::isfinite(f(r, c))) continue;
      throw InputError(source,
                       "",
                       "degenerate input (values too large): the fitted "
                       "features would not be finite (row " +
                           std::to_string(r) + ", column " + std::to_string(c) +
                           "); nothing written");
    }
  }
}

// (T, 22, 3) or (T, 66), float32 or float64, finite, T ≥ 2.
RowMatrixXd ReadIkJoints(const std::string& path) {
  std::vector<int64_t> shape;
  // Finiteness is checked by CheckJoints, which names the frame and joint.
  std::vector<double> v = ReadNpyAsDouble(path, {}, false, &shape);
  const bool ok = (shape.size() == 3 && shape[1] == 22 && shape[2] == 3) ||
                  (shape.size() == 2 && shape[1] == 66);
  if (!ok) {
    throw InputError(path,
                     "",
                     "expected joint positions of shape [T, 22, 3], got " +
                         ShapeString(shape));
  }
  const RowMatrixXd joints = Eigen::Map<RowMatrixXd>(v.data(), shape[0], 66);
  ik::CheckJoints(joints, path);
  return joints;
}

void DoIk(const IkArgs& a) {
  const bool bvh = EndsWith(a.out, ".bvh");
  if (!bvh && !EndsWith(a.out, ".npy")) {
    throw InputError("comand ik",
                     "--out",
                     "expected a .npy or .bvh path, got '" + a.out + "'");
  }
  CheckOneOf("comand ik", "--method", a.method, {"ceres", "analytic"});
  ik::IkOptions options;
  options.method = a.method;
  const RowMatrixXd joints = ReadIkJoints(a.in);
  const ik::IkFit fit = ik::FitMotion(joints, options, a.in);
  CheckFiniteFeatures(a.in, fit.features);
  if (bvh) {
    ik::WriteFitBvh(a.out, fit.motion);
  } else {
    WriteNpyF32(
        a.out, {fit.features.rows(), fit.features.cols()}, fit.features.data());
  }
  LOG(INFO) << "ik (" << a.method << "): " << joints.rows() << " frames, "
            << fit.iterations << " iterations, MPJPE " << 1000.0 * fit.mpjpe
            << " mm -> " << a.out;
}

}  // namespace

void AddIkCommand(CLI::App* app) {
  auto args = std::make_shared<IkArgs>();
  CLI::App* ik = app->add_subcommand(
      "ik", "Joint positions -> rotations -> full 263-d features");
  ik->add_option("--joints",
                 args->in,
                 "Joint positions .npy (T,22,3), metres, Y up, T >= 2")
      ->required();
  ik->add_option("--out",
                 args->out,
                 "Output: features .npy (T-1,263) float32, or .bvh (the "
                 "fitted motion on the target skeleton)")
      ->required();
  ik->add_option("--method", args->method, "ceres | analytic");
  ik->callback([args] { DoIk(*args); });
}

}  // namespace comand
