#pragma once
// The IK fit: joint positions → target-skeleton motion (root + rotations) →
// FK positions → 263-d features (architecture.md §1, "ik").
//
// method "analytic": the swing-only HumanML3D IK of analytic_ik.h.
// method "ceres": that solution as the warm start of a per-sequence
// nonlinear least-squares fit (ik_costs.h) — joint positions against the
// targets, second-difference smoothness of the root and of every local
// rotation, a twist prior at the analytic (zero) twist — by
// Levenberg–Marquardt with a sparse normal-equations Cholesky. Bone lengths
// are those of the target skeleton by construction (FK of rotations).
//
// The 263-d features of a fit are motion::ExtractFeatures (process_file)
// applied to its FK positions, the representation the evaluator was trained
// on; the fit's own rotations are what BVH export (bvh_export.h) uses.

#include <string>
#include <vector>

#include "ik/analytic_ik.h"
#include "ik/ik_options.h"
#include "pipeline/core/eigen_types.h"

namespace comand::ik {

struct IkFit {
  SkeletonMotion motion;  // root [T, 3] and local rotations [T, 88]
  RowMatrixXd positions;  // [T, 66] m: FK of `motion`
  RowMatrixXf features;   // [T − 1, 263] f32: ExtractFeatures(positions)
  double mpjpe = 0.0;  // m: mean ‖positions − input‖ over frames, joints
  int iterations = 0;  // LM iterations taken (0 for the analytic method)
  double initial_cost = 0.0;   // Ceres cost at the warm start (0: analytic)
  double final_cost = 0.0;     // Ceres cost at the end (0: analytic)
  bool converged = true;       // false when Ceres stopped at max_iterations
  std::string solver_message;  // Ceres' termination message (empty: analytic)
};

// Throws InputError(source, "joints", ...) unless `joints` is [T, 66] with
// T ≥ 2 and every value finite; the message names the first bad frame and
// joint.
void CheckJoints(const RowMatrixXd& joints, const std::string& source);

// Fits one motion `joints` [T, 66] (metres, Y up, any world frame). Checks
// the input first (CheckJoints) and `options` (as built in code).
IkFit FitMotion(const RowMatrixXd& joints,
                const IkOptions& options,
                const std::string& source = "");

// FitMotion of every motion, in parallel over motions on `threads` threads
// (0: all cores) with one Ceres thread each; the result of motion i does
// not depend on the thread count. `sources` (empty, or one per motion) name
// the motions in errors; the first bad motion's InputError is rethrown
// after the loop.
std::vector<IkFit> FitMotions(const std::vector<RowMatrixXd>& joints,
                              const IkOptions& options,
                              int threads,
                              const std::vector<std::string>& sources = {});

}  // namespace comand::ik
