// comand_bench_eval: the metric math on HumanML3D-sized embeddings
// (4,384 x 512 float32, evaluation.md §10) against
// ../shared/bench/metrics_ref.py run with /usr/bin/python3 in the same run,
// on the same BLAS (OpenBLAS, OpenMP build) and 2 threads on both sides.
// Rows: FID against scipy's sqrtm route (gate: >= 2x faster and <= 0.2 s),
// FID against the reference's eigh route, and the whole pass (R-precision
// and matching over 137 blocks, FID, Diversity of both sets).
// Usage: comand_bench_eval [work_dir]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "eval/metrics.h"
#include "pipeline/core/npy_io.h"

namespace {

using comand::eval::RowMatrix;
constexpr int kThreads = 2;
constexpr int kRuns = 7;

RowMatrix<float> Normal(int64_t n, int64_t d, uint32_t seed, double scale) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  RowMatrix<float> m(n, d);
  for (int64_t i = 0; i < m.size(); ++i) {
    m.data()[i] = static_cast<float>(normal(rng));
  }
  return m;
}

// Appends `runs` timings of f() (after one warm-up call) to *times.
template <typename F>
void Time(int runs, const F& f, std::vector<double>* times) {
  f();  // warm-up: first-touch pages, BLAS thread start
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    times->push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count());
  }
}

double Median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

const char* kScript = R"(import sys, time, json
import numpy as np
sys.path.insert(0, sys.argv[1])
import metrics_ref as ref
d = sys.argv[2]
runs = int(sys.argv[3])
text, motion, gt = (np.load(d + "/" + n + ".npy") for n in ("text", "motion", "gt"))
def median(f):
    f()
    t = []
    for _ in range(runs):
        t0 = time.perf_counter(); f(); t.append(time.perf_counter() - t0)
    return sorted(t)[len(t) // 2]
def whole():
    out = ref.r_precision_and_matching(text, motion)
    out["fid"] = ref.fid(gt, motion)
    rng = np.random.RandomState(0)
    out["diversity"] = ref.diversity(motion, 300, rng=rng)
    out["diversity_gt"] = ref.diversity(gt, 300, rng=rng)
    return out
res = {
  "fid_sqrtm": ref.fid(gt, motion), "fid_eigh": ref.fid(gt, motion, method="eigh"),
  "t_fid_sqrtm": median(lambda: ref.fid(gt, motion)),
  "t_fid_eigh": median(lambda: ref.fid(gt, motion, method="eigh")),
  "t_whole": median(whole),
}
print(json.dumps(res))
)";

std::string SharedBench() {
  const char* env = std::getenv("COMAND_SHARED");
  return (env != nullptr ? std::string(env)
                         : std::string(COMAND_SOURCE_DIR) + "/../shared") +
         "/bench";
}

// Reads "key": value from the one-line JSON the script prints.
double Field(const std::string& json, const std::string& key) {
  const size_t p = json.find("\"" + key + "\":");
  if (p == std::string::npos) return NAN;
  return std::strtod(json.c_str() + p + key.size() + 3, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  const int64_t n = 4384, d = 512;
  // Paired embeddings sharing a weak signal; GT is another Gaussian.
  const RowMatrix<float> signal = Normal(n, d, 1, 0.1);
  const RowMatrix<float> text = signal + Normal(n, d, 2, 0.4);
  const RowMatrix<float> motion = signal + Normal(n, d, 3, 0.4);
  RowMatrix<float> gt = Normal(n, d, 4, 0.42);
  gt.array() += 0.02f;
  comand::WriteNpyF32(dir + "/text.npy", {n, d}, text.data());
  comand::WriteNpyF32(dir + "/motion.npy", {n, d}, motion.data());
  comand::WriteNpyF32(dir + "/gt.npy", {n, d}, gt.data());

  double fid = 0.0;
  comand::eval::PassResult pass;
  std::vector<double> fid_times, pass_times;
  const auto ours = [&] {
    Time(
        kRuns,
        [&] { fid = comand::eval::Fid(gt, motion, nullptr, kThreads); },
        &fid_times);
    Time(
        kRuns,
        [&] {
          pass = comand::eval::EvaluatePass(
              text, motion, &gt, 32, 300, 0u, kThreads);
        },
        &pass_times);
  };
  // Ours before and after the reference, so that a change in the load of
  // the shared cores during the run weighs on both sides alike.
  ours();
  const std::string script = dir + "/bench_eval_ref.py";
  std::ofstream(script) << kScript;
  const std::string cmd =
      "OMP_NUM_THREADS=2 OPENBLAS_NUM_THREADS=2 "
      "/usr/bin/python3 " +
      script + " " + SharedBench() + " " + dir + " " + std::to_string(kRuns);
  std::string out;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    char buf[4096];
    size_t got;
    while ((got = fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, got);
    pclose(pipe);
  }
  ours();
  const double t_fid = Median(fid_times);
  const double t_whole = Median(pass_times);
  const double ref_sqrtm = Field(out, "t_fid_sqrtm");
  const double ref_eigh = Field(out, "t_fid_eigh");
  const double ref_whole = Field(out, "t_whole");
  const double ref_fid = Field(out, "fid_sqrtm");
  const bool gate = t_fid <= 0.2 && ref_sqrtm / t_fid >= 2.0;

  char line[768];
  std::snprintf(
      line,
      sizeof(line),
      "| eval | FID, 4,384 x 512 float32 vs 4,384 x 512, %d threads, "
      "median of 2 x %d (gate: >= 2x faster and <= 0.2 s: %s) | %.3f s "
      "(FID %.9g) | %.3f s, FID %.9g (metrics_ref, scipy sqrtm) | "
      "%.3fx time (%.1fx faster), FID rel. diff %.1e |",
      kThreads,
      kRuns,
      gate ? "pass" : "FAIL",
      t_fid,
      fid,
      ref_sqrtm,
      ref_fid,
      t_fid / ref_sqrtm,
      ref_sqrtm / t_fid,
      std::abs(fid - ref_fid) / std::abs(ref_fid));
  std::cout << line << "\n";
  std::snprintf(line,
                sizeof(line),
                "| eval | FID, same sets, against the reference's eigh route | "
                "%.3f s | %.3f s (metrics_ref eigh, numpy) | %.3fx time |",
                t_fid,
                ref_eigh,
                t_fid / ref_eigh);
  std::cout << line << "\n";
  std::snprintf(
      line,
      sizeof(line),
      "| eval | whole pass: R-precision + matching (137 blocks of 32), "
      "FID, Diversity of both sets (300 pairs), 4,384 x 512, %d "
      "threads | %.3f s (top-3 %.4f) | %.3f s (metrics_ref) | %.3fx "
      "time |",
      kThreads,
      t_whole,
      pass.matching.r_precision[2],
      ref_whole,
      t_whole / ref_whole);
  std::cout << line << std::endl;
  if (!std::isfinite(ref_sqrtm)) {
    std::cerr << "bench_eval: the reference did not run: " << cmd << "\n";
  }
  return 0;
}
