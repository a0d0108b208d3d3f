// Benchmark of the HumanML3D motion representation: ExtractFeatures +
// RecoverFromRic on the 170-frame sample clip 012314, on one core (median
// over many repetitions) and as frames/s over many clips with OpenMP.
//
// Usage: comand_bench_motion [SHARED_DIR] [--reps N] [--clips N]
// SHARED_DIR defaults to $COMAND_SHARED, else <source>/../shared.
// Prints one Markdown table row per measurement to stdout (no header:
// scripts/bench.sh adds it), `| suite | measurement | ours | reference | ratio
// |`.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <omp.h>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/error.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/motion/recover.h"
#include "pipeline/core/npy_io.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPythonReferenceMs =
    13.5;  // process_file + recover_from_ric, 170 frames

struct Args {
  std::string shared;
  int reps = 3000;
  int clips = 4000;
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

double Ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median wall time in ms of `fn` over `reps` calls after a short warm-up.
template <typename Fn>
double MedianMs(int reps, Fn&& fn) {
  for (int i = 0; i < std::min(reps, 50); ++i) fn();
  std::vector<double> times(reps);
  for (int i = 0; i < reps; ++i) {
    const Clock::time_point start = Clock::now();
    fn();
    times[i] = Ms(Clock::now() - start);
  }
  return Median(times);
}

// frames/s of features + recover over `num_clips` copies of `joints` on
// `threads` threads; the best of 3 runs.
double FramesPerSecond(const comand::RowMatrixXd& joints,
                       int num_clips,
                       int threads,
                       float* sink) {
  double best = 0.0;
  for (int run = 0; run < 3; ++run) {
    std::vector<float> sinks(num_clips, 0.0f);
    bool failed = false;
    const Clock::time_point start = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 8)
    for (int c = 0; c < num_clips; ++c) {
      try {
        const comand::RowMatrixXf f = comand::motion::ExtractFeatures(joints);
        const comand::RowMatrixXf p = comand::motion::RecoverFromRic(f);
        sinks[c] = f(0, 0) + p(p.rows() - 1, 0);
      } catch (const std::exception&) {
        failed = true;  // no exception may leave the OpenMP region
      }
    }
    const double seconds = Ms(Clock::now() - start) / 1000.0;
    if (failed) {
      std::fprintf(stderr, "a clip failed\n");
      std::exit(EXIT_FAILURE);
    }
    for (float s : sinks) *sink += s;
    best = std::max(best,
                    static_cast<double>(num_clips) * joints.rows() / seconds);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  const std::string path =
      args.shared + "/data/humanml3d-sample/new_joints/012314.npy";
  comand::RowMatrixXd joints;
  try {
    std::vector<int64_t> shape;
    const std::vector<float> v =
        comand::ReadNpyAsFloat(path, {-1, 22, 3}, true, &shape);
    joints = Eigen::Map<const comand::RowMatrixXf>(v.data(), shape[0], 66)
                 .cast<double>();
  } catch (const comand::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return EXIT_FAILURE;
  }
  const int frames = static_cast<int>(joints.rows());
  float sink = 0.0f;
  const comand::RowMatrixXf features = comand::motion::ExtractFeatures(joints);

  const double both_ms = MedianMs(args.reps, [&] {
    const comand::RowMatrixXf f = comand::motion::ExtractFeatures(joints);
    const comand::RowMatrixXf p = comand::motion::RecoverFromRic(f);
    sink += f(0, 0) + p(0, 1);
  });
  const double features_ms = MedianMs(args.reps, [&] {
    const comand::RowMatrixXf f = comand::motion::ExtractFeatures(joints);
    sink += f(0, 0);
  });
  const double recover_ms = MedianMs(args.reps, [&] {
    const comand::RowMatrixXf p = comand::motion::RecoverFromRic(features);
    sink += p(0, 1);
  });
  const double fps1 = FramesPerSecond(joints, args.clips, 1, &sink);
  const double fps2 = FramesPerSecond(joints, args.clips, 2, &sink);

  std::printf(
      "| motion | features+recover, %d frames, 1 core | %.3f ms/clip | %.1f ms "
      "(Python ref) | %.0fx |\n",
      frames,
      both_ms,
      kPythonReferenceMs,
      kPythonReferenceMs / both_ms);
  std::printf(
      "| motion | features only, %d frames, 1 core | %.3f ms/clip | | |\n",
      frames,
      features_ms);
  std::printf(
      "| motion | recover_from_ric only, %d frames, 1 core | %.3f ms/clip | | "
      "|\n",
      frames - 1,
      recover_ms);
  std::printf(
      "| motion | features+recover, %d clips x %d frames, 1 thread | %.0f "
      "frames/s | | |\n",
      args.clips,
      frames,
      fps1);
  std::printf(
      "| motion | features+recover, %d clips x %d frames, 2 threads (OpenMP) | "
      "%.0f frames/s | %.0f frames/s "
      "(1 thread) | %.2fx |\n",
      args.clips,
      frames,
      fps2,
      fps1,
      fps2 / fps1);
  std::fflush(stdout);
  std::fprintf(stderr, "checksum %g\n", static_cast<double>(sink));
  return EXIT_SUCCESS;
}
