// Benchmark of the IK (ik/): the analytic HumanML3D IK and the Ceres fitter
// on 196-frame sequences (the sample clip 012314 decoded to positions, 170
// frames, extended to 196 by playing its last 26 frames backwards). The
// Ceres input is corrupted like the tests: ±5% bone-length errors and 1 cm
// Gaussian noise per coordinate (seeded).
//
// Usage: comand_bench_ik [SHARED_DIR] [--reps N] [--clips N]
// Prints Markdown table rows `| suite | measurement | ours | reference |
// ratio |` to stdout (scripts/bench.sh adds the header). The reference
// column holds the targets of issue #6.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "ik/analytic_ik.h"
#include "ik/solver.h"
#include "pipeline/core/eigen_types.h"
#include "pipeline/core/error.h"
#include "pipeline/core/motion/recover.h"
#include "pipeline/core/npy_io.h"

namespace {

using Clock = std::chrono::steady_clock;
using comand::RowMatrixXd;
constexpr int kFrames = 196;
constexpr double kAnalyticTarget = 200000.0;  // frames/s, one core
constexpr double kCeresTarget = 200.0;        // frames/s per core

struct Args {
  std::string shared;
  int reps = 2000;
  int clips = 8;
};

Args ParseArgs(int argc, char** argv) {
  Args args;
  const char* env = std::getenv("COMAND_SHARED");
  args.shared =
      env != nullptr ? env : std::string(COMAND_SOURCE_DIR) + "/../shared";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
      args.reps = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--clips") == 0 && i + 1 < argc) {
      args.clips = std::max(1, std::atoi(argv[++i]));
    } else {
      args.shared = argv[i];
    }
  }
  return args;
}

// CPU seconds of the calling thread: the cost of a fit on one core, not
// inflated when other processes share the cores (Ceres runs on this thread
// with num_threads = 1 and one BLAS thread).
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Median seconds of `fn` over `reps` calls after a short warm-up.
template <typename Fn>
double MedianSeconds(int reps, Fn&& fn) {
  for (int i = 0; i < std::min(reps, 20); ++i) fn();
  std::vector<double> times(reps);
  for (int i = 0; i < reps; ++i) {
    const Clock::time_point start = Clock::now();
    fn();
    times[i] = Seconds(Clock::now() - start);
  }
  std::sort(times.begin(), times.end());
  return times[reps / 2];
}

RowMatrixXd Extend(const RowMatrixXd& clip) {
  RowMatrixXd out(kFrames, clip.cols());
  const Eigen::Index n = clip.rows();
  for (Eigen::Index t = 0; t < kFrames; ++t) {
    out.row(t) = clip.row(t < n ? t : 2 * (n - 1) - t);
  }
  return out;
}

RowMatrixXd Corrupt(const RowMatrixXd& clean, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> scale(0.95, 1.05);
  std::normal_distribution<double> gauss(0.0, 0.01);
  double factor[comand::ik::kNumJoints];
  for (double& f : factor) f = scale(rng);
  RowMatrixXd out(clean.rows(), clean.cols());
  for (Eigen::Index t = 0; t < clean.rows(); ++t) {
    out.row(t).segment<3>(0) = clean.row(t).segment<3>(0);
    for (int n = 1; n < comand::ik::kNumJoints; ++n) {
      const int c = comand::ik::kFkOrder[n];
      const int p = comand::motion::kParents[c];
      out.row(t).segment<3>(3 * c) =
          out.row(t).segment<3>(3 * p) +
          factor[c] *
              (clean.row(t).segment<3>(3 * c) - clean.row(t).segment<3>(3 * p));
    }
  }
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] += gauss(rng);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  const std::string path =
      args.shared + "/data/humanml3d-sample/new_joint_vecs/012314.npy";
  RowMatrixXd clean;
  try {
    std::vector<int64_t> shape;
    const std::vector<float> v =
        comand::ReadNpyAsFloat(path, {-1, 263}, true, &shape);
    const comand::RowMatrixXf f =
        Eigen::Map<const comand::RowMatrixXf>(v.data(), shape[0], 263);
    const RowMatrixXd decoded =
        Extend(comand::motion::RecoverFromRic(f).cast<double>());
    const comand::ik::SkeletonMotion m = comand::ik::AnalyticIk(decoded);
    clean = comand::ik::ForwardKinematics(m.root_positions, m.local_rotations);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return EXIT_FAILURE;
  }
  double sink = 0.0;
  // Analytic IK alone (heading + swing rotations) and with FK.
  const double analytic_s = MedianSeconds(args.reps, [&] {
    const comand::ik::SkeletonMotion m = comand::ik::AnalyticIk(clean);
    sink += m.local_rotations(kFrames - 1, 5);
  });
  const double analytic_fk_s = MedianSeconds(args.reps, [&] {
    const comand::ik::SkeletonMotion m = comand::ik::AnalyticIk(clean);
    const RowMatrixXd p =
        comand::ik::ForwardKinematics(m.root_positions, m.local_rotations);
    sink += p(kFrames - 1, 5);
  });
  // Ceres on noisy input, one clip after another on one thread.
  std::vector<RowMatrixXd> noisy;
  for (int c = 0; c < args.clips; ++c) noisy.push_back(Corrupt(clean, c + 1));
  const comand::ik::IkOptions options;
  double ceres_s = 0.0, ceres_cpu_s = 0.0, mpjpe_clean = 0.0, mpjpe_fit = 0.0,
         mpjpe_in = 0.0;
  int iterations = 0, converged = 0;
  for (int c = 0; c < args.clips; ++c) {
    const Clock::time_point start = Clock::now();
    const double cpu_start = ThreadCpuSeconds();
    const comand::ik::IkFit fit = comand::ik::FitMotion(noisy[c], options);
    ceres_cpu_s += ThreadCpuSeconds() - cpu_start;
    ceres_s += Seconds(Clock::now() - start);
    mpjpe_clean += comand::ik::Mpjpe(fit.positions, clean);
    mpjpe_in += comand::ik::Mpjpe(noisy[c], clean);
    mpjpe_fit += fit.mpjpe;
    iterations += fit.iterations;
    converged += fit.converged ? 1 : 0;
  }
  const Clock::time_point start2 = Clock::now();
  const std::vector<comand::ik::IkFit> fits2 =
      comand::ik::FitMotions(noisy, options, 2);
  const double ceres2_s = Seconds(Clock::now() - start2);
  sink += fits2[0].mpjpe;

  const double n = args.clips;
  const double analytic_fps = kFrames / analytic_s;
  const double ceres_fps = n * kFrames / ceres_s;
  std::printf(
      "| ik | analytic IK, %d frames, 1 core | %.0f frames/s | %.0f frames/s "
      "(target) | %.2fx |\n",
      kFrames,
      analytic_fps,
      kAnalyticTarget,
      analytic_fps / kAnalyticTarget);
  std::printf(
      "| ik | analytic IK + FK, %d frames, 1 core | %.0f frames/s | | |\n",
      kFrames,
      kFrames / analytic_fk_s);
  std::printf(
      "| ik | Ceres fit (noisy, %d iterations max), %d clips x %d frames, 1 "
      "core | %.0f frames/s | %.0f frames/s (target) | %.2fx |\n",
      options.max_iterations,
      args.clips,
      kFrames,
      ceres_fps,
      kCeresTarget,
      ceres_fps / kCeresTarget);
  std::printf(
      "| ik | Ceres fit, same clips, per CPU-second of its thread | %.0f "
      "frames/s | %.0f frames/s (target) | %.2fx |\n",
      n * kFrames / ceres_cpu_s,
      kCeresTarget,
      n * kFrames / ceres_cpu_s / kCeresTarget);
  std::printf(
      "| ik | Ceres fit, same clips, 2 threads (OpenMP over clips) | %.0f "
      "frames/s | %.0f frames/s (1 thread) | %.2fx |\n",
      n * kFrames / ceres2_s,
      ceres_fps,
      (n * kFrames / ceres2_s) / ceres_fps);
  std::printf(
      "| ik | Ceres MPJPE to clean positions (mean over clips) | %.2f mm | "
      "%.2f mm (noisy input) | %.2fx |\n",
      1e3 * mpjpe_clean / n,
      1e3 * mpjpe_in / n,
      mpjpe_clean / mpjpe_in);
  std::printf("| ik | Ceres MPJPE to its noisy input | %.2f mm | | |\n",
              1e3 * mpjpe_fit / n);
  std::printf(
      "| ik | Ceres iterations per clip (mean; converged %d/%d) | %.1f | %d "
      "(max) | |\n",
      converged,
      args.clips,
      iterations / n,
      options.max_iterations);
  std::fflush(stdout);
  std::fprintf(stderr, "checksum %g\n", sink);
  return EXIT_SUCCESS;
}
