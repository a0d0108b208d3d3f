#include "ik/solver.h"

#include <cmath>
#include <memory>
#include <sstream>

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <glog/logging.h>
#include <omp.h>

#include "ik/ik_costs.h"
#include "pipeline/core/error.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/parallel.h"

namespace comand::ik {
namespace {

// CHOLMOD's supernodal factorization calls the OpenMP BLAS, which sizes its
// team by this thread's nthreads ICV unless it is inside an active parallel
// region. A 1-thread team of our loop over sequences is not active, so the
// BLAS would start threads of its own there: oversubscribed cores and sums
// whose order depends on the thread count. Setting the ICV to 1 around the
// solve (and restoring it) keeps every solve on its own thread.
class OneBlasThread {
 public:
  OneBlasThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneBlasThread() { omp_set_num_threads(saved_); }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  int saved_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(const IkOptions& o) {
  // Residuals are weighted, so the loss bends at weight × loss_scale.
  const double scale = o.position_weight * o.loss_scale;
  if (o.loss == "huber") return std::make_unique<ceres::HuberLoss>(scale);
  if (o.loss == "cauchy") return std::make_unique<ceres::CauchyLoss>(scale);
  return nullptr;
}

ceres::Solver::Options SolverOptions(const IkOptions& o) {
  ceres::Solver::Options s;
  s.max_num_iterations = o.max_iterations;
  s.function_tolerance = o.function_tolerance;
  s.gradient_tolerance = o.gradient_tolerance;
  s.parameter_tolerance = o.parameter_tolerance;
  s.num_threads = 1;  // parallelism is across sequences (style.md §9)
  s.logging_type = ceres::SILENT;
  s.minimizer_progress_to_stdout = false;
  if (o.linear_solver == "cgnr") {
    s.linear_solver_type = ceres::CGNR;
  } else {
    s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    s.sparse_linear_algebra_library_type =
        ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
            ? ceres::SUITE_SPARSE
            : ceres::EIGEN_SPARSE;
  }
  return s;
}

// The residual blocks of frame t: its 22 joint positions and 21 twist
// priors, and the smoothness terms centred on t (1 ≤ t ≤ T − 2).
void AddFrameResiduals(const RowMatrixXd& joints,
                       const IkOptions& o,
                       Eigen::Index t,
                       ceres::LossFunction* loss,
                       SkeletonMotion* motion,
                       ceres::Problem* problem) {
  double* root = motion->root_positions.data();    // row-major [T, 3]
  double* quats = motion->local_rotations.data();  // row-major [T, 88]
  auto q_of = [&](Eigen::Index frame, int c) {
    return quats + frame * kQuatWidth + 4 * c;
  };
  const double* r = q_of(t, 0);  // held at the analytic heading
  std::vector<double*> blocks;
  blocks.reserve(kMaxPositionDepth + 1);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointPath path = PositionPath(j);
    blocks.assign(1, root + 3 * t);
    for (int i = 0; i < path.depth; ++i) {
      blocks.push_back(q_of(t, path.joints[i]));
    }
    problem->AddResidualBlock(
        CreateJointPositionCost(
            j, joints.row(t).data() + 3 * j, r, o.position_weight),
        loss,
        blocks);
  }
  for (int c = 1; c < kNumJoints; ++c) {
    const JointPath path = RotationPath(c);
    blocks.clear();
    for (int i = 0; i < path.depth; ++i) {
      blocks.push_back(q_of(t, path.joints[i]));
    }
    problem->AddResidualBlock(
        CreateTwistCost(c, r, o.twist_weight), nullptr, blocks);
  }
  if (t == 0 || t + 1 == joints.rows()) return;
  if (o.root_smoothness_weight > 0.0) {
    problem->AddResidualBlock(new AccelerationCost<3>(o.root_smoothness_weight),
                              nullptr,
                              root + 3 * (t - 1),
                              root + 3 * t,
                              root + 3 * (t + 1));
  }
  if (o.rotation_smoothness_weight > 0.0) {
    for (int c = 1; c < kNumJoints; ++c) {
      problem->AddResidualBlock(
          new AccelerationCost<4>(o.rotation_smoothness_weight),
          nullptr,
          q_of(t - 1, c),
          q_of(t, c),
          q_of(t + 1, c));
    }
  }
}

// Refines `motion` (the analytic warm start) in place; fills the Ceres
// fields of `fit`.
void SolveCeres(const RowMatrixXd& joints,
                const IkOptions& o,
                SkeletonMotion* motion,
                IkFit* fit) {
  const Eigen::Index num_frames = joints.rows();
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::QuaternionManifold quaternion_manifold;
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(o);
  double* root = motion->root_positions.data();    // row-major [T, 3]
  double* quats = motion->local_rotations.data();  // row-major [T, 88]
  auto q_of = [&](Eigen::Index t, int c) {
    return quats + t * kQuatWidth + 4 * c;
  };
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    problem.AddParameterBlock(root + 3 * t, 3);
    for (int c = 1; c < kNumJoints; ++c) {
      problem.AddParameterBlock(q_of(t, c), 4, &quaternion_manifold);
    }
  }
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    AddFrameResiduals(joints, o, t, loss.get(), motion, &problem);
  }
  const ceres::Solver::Options solver_options = SolverOptions(o);
  std::string error;
  CHECK(solver_options.IsValid(&error)) << error;
  ceres::Solver::Summary summary;
  {
    const OneBlasThread one_blas_thread;
    ceres::Solve(solver_options, &problem, &summary);
  }
  // No logging here: this runs inside FitMotions' parallel loop. The caller
  // reads `converged` and `solver_message`.
  fit->iterations =
      summary.num_successful_steps + summary.num_unsuccessful_steps;
  fit->initial_cost = summary.initial_cost;
  fit->final_cost = summary.final_cost;
  fit->converged = summary.termination_type == ceres::CONVERGENCE;
  fit->solver_message = summary.message;
  if (!summary.IsSolutionUsable()) {
    // Keep the warm start rather than whatever a failed solve left behind.
    *motion = AnalyticIk(joints);
    fit->converged = false;
    fit->solver_message =
        "not usable, kept the analytic IK: " + summary.message;
    return;
  }
  // The manifold keeps unit norm up to rounding; make it exact.
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    for (int c = 1; c < kNumJoints; ++c) {
      Eigen::Map<Eigen::Vector4d> q(q_of(t, c));
      q.normalize();
    }
  }
}

}  // namespace

void CheckJoints(const RowMatrixXd& joints, const std::string& source) {
  if (joints.cols() != kPositionWidth) {
    std::ostringstream msg;
    msg << "expected joint positions [T, 22, 3] (T x 66), got ["
        << joints.rows() << ", " << joints.cols() << "] ("
        << joints.cols() / 3.0 << " joints)";
    throw InputError(source, "joints", msg.str());
  }
  if (joints.rows() < 2) {
    throw InputError(source,
                     "joints",
                     "expected at least 2 frames, got " +
                         std::to_string(joints.rows()) +
                         " (the features need frame t+1)");
  }
  for (Eigen::Index t = 0; t < joints.rows(); ++t) {
    for (int c = 0; c < kPositionWidth; ++c) {
      if (!std::isfinite(joints(t, c))) {
        std::ostringstream msg;
        msg << "expected finite positions, got " << joints(t, c) << " at frame "
            << t << ", joint " << c / 3 << " (" << motion::kJointNames[c / 3]
            << "), axis "
            << "xyz"[c % 3];
        throw InputError(source, "joints", msg.str());
      }
    }
  }
}

IkFit FitMotion(const RowMatrixXd& joints,
                const IkOptions& options,
                const std::string& source) {
  CheckJoints(joints, source);
  options.Check(ConfigNode::Detached(source.empty() ? "ik" : source, "ik"));
  IkFit fit;
  fit.motion = AnalyticIk(joints);
  if (options.method == "ceres" && options.max_iterations > 0) {
    SolveCeres(joints, options, &fit.motion, &fit);
  }
  fit.positions =
      ForwardKinematics(fit.motion.root_positions, fit.motion.local_rotations);
  fit.mpjpe = Mpjpe(fit.positions, joints);
  motion::FeatureOptions feature_options;
  feature_options.foot_threshold = options.foot_threshold;
  feature_options.source = source;
  fit.features = motion::ExtractFeatures(fit.positions, feature_options);
  return fit;
}

std::vector<IkFit> FitMotions(const std::vector<RowMatrixXd>& joints,
                              const IkOptions& options,
                              int threads,
                              const std::vector<std::string>& sources) {
  CHECK(sources.empty() || sources.size() == joints.size());
  std::vector<IkFit> fits(joints.size());
  ParallelFor(static_cast<int64_t>(joints.size()),
              threads,
              Schedule::kDynamic,
              [&](int64_t i) {
                fits[i] =
                    FitMotion(joints[i],
                              options,
                              sources.empty() ? "motion " + std::to_string(i)
                                              : sources[i]);
              });
  double sum_mpjpe = 0.0, max_cost = 0.0, sum_cost = 0.0;
  int64_t not_converged = 0;
  for (size_t i = 0; i < fits.size(); ++i) {
    const IkFit& fit = fits[i];
    sum_mpjpe += fit.mpjpe;
    sum_cost += fit.final_cost;
    max_cost = std::max(max_cost, fit.final_cost);
    if (!fit.converged) {
      ++not_converged;
      VLOG(1) << "ik: motion " << i
              << " did not converge: " << fit.solver_message;
    }
  }
  if (!fits.empty()) {
    LOG(INFO) << "ik (" << options.method << "): " << fits.size()
              << " motions, mean MPJPE " << 1000.0 * sum_mpjpe / fits.size()
              << " mm, final cost mean " << sum_cost / fits.size() << " max "
              << max_cost << ", " << not_converged
              << " stopped before convergence";
  }
  return fits;
}

}  // namespace comand::ik
