// `comand features`, `comand recover` and `comand bvh`: the HumanML3D
// representation and BVH import on single files (architecture.md §2).

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/motion/recover.h"
#include "pipeline/core/npy_io.h"

namespace comand {
namespace {

struct MotionArgs {
  std::string in, out;
  double foot_threshold = 0.002;
  std::string mapping = "auto";
  double scale = 0.01;
};

// The HumanML3D math has no guard against degenerate geometry (features.h,
// quirk Q6): coincident joints or huge coordinates give NaN or inf. A
// command fails then, naming its input, instead of writing such an array.
void CheckFiniteOutput(const std::string& source,
                       const RowMatrixXf& m,
                       const std::string& what) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (std::isfinite(m(r, c))) continue;
      throw InputError(source,
                       "",
                       "degenerate input (coincident joints or values too "
                       "large): the " +
                           what + " would not be finite (row " +
                           std::to_string(r) + ", column " + std::to_string(c) +
                           "); nothing written");
    }
  }
}

// Reads (T, 22, 3) or (T, 66) positions; float32 or float64; finite; T >= 2.
RowMatrixXd ReadJoints(const std::string& path) {
  std::vector<int64_t> shape;
  std::vector<double> v = ReadNpyAsDouble(path, {}, true, &shape);
  const bool ok = (shape.size() == 3 && shape[1] == 22 && shape[2] == 3) ||
                  (shape.size() == 2 && shape[1] == 66);
  if (!ok)
    throw InputError(path,
                     "",
                     "expected joint positions of shape [T, 22, 3], got " +
                         ShapeString(shape));
  if (shape[0] < 2) {
    throw InputError(
        path,
        "",
        "need at least 2 frames (features use the next frame), got " +
            std::to_string(shape[0]));
  }
  return Eigen::Map<RowMatrixXd>(v.data(), shape[0], 66);
}

void DoFeatures(const MotionArgs& a) {
  const RowMatrixXd joints = ReadJoints(a.in);
  motion::FeatureOptions options;
  options.foot_threshold = a.foot_threshold;
  options.source = a.in;
  options.Check();
  const RowMatrixXf f = motion::ExtractFeatures(joints, options);
  CheckFiniteOutput(a.in, f, "features");
  WriteNpyF32(a.out, {f.rows(), f.cols()}, f.data());
  LOG(INFO) << "features: " << joints.rows() << " frames -> " << f.rows()
            << " x 263 in " << a.out;
}

void DoRecover(const MotionArgs& a) {
  std::vector<int64_t> shape;
  std::vector<float> v = ReadNpyAsFloat(a.in, {-1, 263}, true, &shape);
  const Eigen::Map<RowMatrixXf> f(v.data(), shape[0], 263);
  const RowMatrixXf joints = motion::RecoverFromRic(f, a.in);
  CheckFiniteOutput(a.in, joints, "joint positions");
  WriteNpyF32(a.out, {joints.rows(), 22, 3}, joints.data());
  LOG(INFO) << "recover: " << f.rows() << " rows -> " << joints.rows()
            << " x 22 x 3 in " << a.out;
}

void DoBvh(const MotionArgs& a) {
  mocap::BvhImportOptions options;
  options.mapping = a.mapping;
  if (options.mapping == "auto") {
    // Files this project writes (HumanML3D joint names, root "pelvis") read
    // back with the humanml3d mapping; any other file as Bandai's.
    const std::string text = ReadFile(a.in);
    options.mapping =
        text.find("ROOT pelvis") != std::string::npos ? "humanml3d" : "bandai";
  }
  options.scale = a.scale;
  options.Check("comand bvh", "bvh");
  const RowMatrixXd joints = mocap::LoadBvhAsHumanMl3dJoints(a.in, options);
  const RowMatrixXf out = joints.cast<float>();
  WriteNpyF32(a.out, {out.rows(), 22, 3}, out.data());
  LOG(INFO) << "bvh: " << a.in << " -> " << out.rows()
            << " frames at 20 fps in " << a.out;
}

}  // namespace

void AddMotionCommands(CLI::App* app) {
  auto args = std::make_shared<MotionArgs>();
  CLI::App* features = app->add_subcommand(
      "features", "HumanML3D processing of raw joints (T,22,3) -> (T-1,263)");
  features
      ->add_option(
          "--joints", args->in, "Joint positions .npy (T,22,3), metres, Y up")
      ->required();
  features
      ->add_option("--out", args->out, "Output features .npy (T-1,263) float32")
      ->required();
  features->add_option("--foot-threshold",
                       args->foot_threshold,
                       "Squared foot displacement for contacts (m^2)");
  features->callback([args] { DoFeatures(*args); });

  CLI::App* recover = app->add_subcommand(
      "recover", "263-d features -> joint positions (T,22,3)");
  recover->add_option("--features", args->in, "Features .npy (T,263)")
      ->required();
  recover->add_option("--out", args->out, "Output joints .npy (T,22,3) float32")
      ->required();
  recover->callback([args] { DoRecover(*args); });

  CLI::App* bvh = app->add_subcommand(
      "bvh",
      "BVH (.bvh or .bvh.gz) -> 22 HumanML3D joints at 20 fps (world, metres)");
  bvh->add_option("--in", args->in, "BVH file")->required();
  bvh->add_option("--out", args->out, "Output joints .npy (T,22,3) float32")
      ->required();
  bvh->add_option("--mapping",
                  args->mapping,
                  "Joint mapping: auto (humanml3d for a root named pelvis, "
                  "else bandai) | bandai | humanml3d");
  bvh->add_option(
      "--scale", args->scale, "File units to metres (centimetres: 0.01)");
  bvh->callback([args] { DoBvh(*args); });
}

}  // namespace comand
