// Agreement with ../shared/bench/metrics_ref.py (numpy + scipy), run in the
// test with /usr/bin/python3 on embeddings the test writes. Tolerances:
// R-precision hits identical; matching score, Diversity and MultiModality
// relative 1e-6 in float32 (different summation orders of float32 dots),
// 1e-12 in float64; FID relative 1e-6 (float32 inputs: the reference's mean
// term is a float32 dot) or 1e-9 (float64) against scipy's sqrtm, 1e-6
// against the reference's eigh route on singular covariances (N <= D), where
// §10 of evaluation.md measured sqrtm itself to 2.8e-6.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eval/metrics.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "tests/eval/eval_test_util.h"
#include "tests/testing/test_util.h"

namespace comand::eval {
namespace {

using comand::testing::RunProcess;
using comand::testing::SharedPath;
using comand::testing::TestDir;
using testing::RandomNormal;

struct RefCase {
  int64_t n = 0, n_gt = 0, d = 0;
  bool float64 = false;
  uint32_t seed = 0;
  int64_t diversity_times = 300;
  int64_t mm_texts = 0;  // > 0: also MultiModality on [mm_texts, 30, d]
  std::string fid_method = "sqrtm";
  double signal = 0.1;  // std of the shared text/motion component
};

template <typename Scalar>
void Write(const std::string& path,
           const RowMatrix<Scalar>& m,
           std::vector<int64_t> shape = {}) {
  if (shape.empty()) shape = {m.rows(), m.cols()};
  if constexpr (sizeof(Scalar) == sizeof(float)) {
    WriteNpyF32(path, shape, m.data());
  } else {
    WriteNpyF64(path, shape, m.data());
  }
}

double RelDiff(double ours, double ref) {
  return std::abs(ours - ref) / std::max(1.0, std::abs(ref));
}

// Writes the case's embeddings, runs the reference CLI, compares.
template <typename Scalar>
void Compare(const RefCase& c) {
  const std::string dir = TestDir();
  // Paired embeddings that share a weak signal (R-precision well below 1):
  // text = s + noise, motion = s + other noise; the GT set is another
  // Gaussian, slightly shifted.
  const RowMatrix<Scalar> signal = RandomNormal<Scalar>(c.n, c.d, 99, c.signal);
  const RowMatrix<Scalar> text =
      signal + RandomNormal<Scalar>(c.n, c.d, 100, 0.4);
  const RowMatrix<Scalar> motion =
      signal + RandomNormal<Scalar>(c.n, c.d, 101, 0.4);
  RowMatrix<Scalar> gt = RandomNormal<Scalar>(c.n_gt, c.d, 102, 0.42);
  gt.array() += Scalar(0.02);
  Write(dir + "/text.npy", text);
  Write(dir + "/motion.npy", motion);
  Write(dir + "/gt.npy", gt);
  RowMatrix<Scalar> mm;
  std::string cmd =
      "/usr/bin/python3 " + SharedPath("bench/metrics_ref.py") + " --text " +
      dir + "/text.npy --motion " + dir + "/motion.npy --gt " + dir +
      "/gt.npy --seed " + std::to_string(c.seed) + " --diversity-times " +
      std::to_string(c.diversity_times) + " --fid-method " + c.fid_method;
  if (c.mm_texts > 0) {
    mm = RandomNormal<Scalar>(c.mm_texts * 30, c.d, 103, 0.3);
    Write(dir + "/mm.npy", mm, {c.mm_texts, 30, c.d});
    cmd += " --mm " + dir + "/mm.npy";
  }
  cmd += " > " + dir + "/ref.json";
  ASSERT_TRUE(RunProcess({"/bin/sh", "-c", cmd}))
      << "metrics_ref.py failed (needs /usr/bin/python3 with numpy, scipy): "
      << cmd;
  const Json ref = ReadJson(dir + "/ref.json");

  const PassResult ours =
      EvaluatePass(text, motion, &gt, 32, c.diversity_times, c.seed, 0);
  const bool f64 = sizeof(Scalar) == sizeof(double);
  const double tol = f64 ? 1e-12 : 1e-6;
  const double fid_tol = c.fid_method == "eigh" ? 1e-6 : (f64 ? 1e-9 : 1e-6);
  for (int k = 0; k < kTopK; ++k) {
    EXPECT_EQ(ours.matching.hits[k], ref["hits"][k].get<int64_t>()) << k;
  }
  EXPECT_EQ(ours.matching.n_evaluated, ref["n_evaluated"].get<int64_t>());
  const double d_match = RelDiff(ours.matching.matching_score,
                                 ref["matching_score"].get<double>());
  const double d_fid = RelDiff(ours.fid, ref["fid"].get<double>());
  const double d_div = RelDiff(ours.diversity, ref["diversity"].get<double>());
  const double d_div_gt =
      RelDiff(ours.diversity_gt, ref["diversity_gt"].get<double>());
  EXPECT_LE(d_match, tol);
  EXPECT_LE(d_fid, fid_tol) << "ours " << ours.fid << " ref " << ref["fid"];
  EXPECT_LE(d_div, tol);
  EXPECT_LE(d_div_gt, tol);
  double d_mm = 0.0;
  if (c.mm_texts > 0) {
    // The reference draws the MultiModality pairs after both Diversities.
    LegacyRandomState rng(c.seed);
    Diversity(motion, c.diversity_times, &rng);
    Diversity(gt, c.diversity_times, &rng);
    const double ours_mm = MultiModality(mm, 30, kMmTimes, &rng);
    d_mm = RelDiff(ours_mm, ref["multimodality"].get<double>());
    EXPECT_LE(d_mm, tol);
  }
  std::printf(
      "  vs metrics_ref (%s, N %lld/%lld, D %lld, fid %s): fid %.9g (ref "
      "%.9g) rel %.2e; matching rel %.2e; diversity rel %.2e / %.2e; mm rel "
      "%.2e; hits %lld %lld %lld\n",
      f64 ? "float64" : "float32",
      static_cast<long long>(c.n),
      static_cast<long long>(c.n_gt),
      static_cast<long long>(c.d),
      c.fid_method.c_str(),
      ours.fid,
      ref["fid"].get<double>(),
      d_fid,
      d_match,
      d_div,
      d_div_gt,
      d_mm,
      static_cast<long long>(ours.matching.hits[0]),
      static_cast<long long>(ours.matching.hits[1]),
      static_cast<long long>(ours.matching.hits[2]));
}

TEST(MetricsReference, HumanMl3dSizedFloat32) {
  RefCase c;
  c.n = 4384;
  c.n_gt = 4384;
  c.d = 512;
  c.seed = 0;
  c.mm_texts = 100;
  Compare<float>(c);
}

TEST(MetricsReference, PartialBlockFloat64WithMultiModality) {
  RefCase c;
  c.n = 1000;  // 31 blocks and 8 dropped rows
  c.n_gt = 900;
  c.d = 64;
  c.float64 = true;
  c.seed = 1234;
  c.signal = 0.25;
  c.mm_texts = 100;
  Compare<double>(c);
}

TEST(MetricsReference, SingularCovariancesEighRoute) {
  RefCase c;
  c.n = 400;
  c.n_gt = 400;
  c.d = 512;
  c.seed = 4294967295u;
  c.diversity_times = 200;
  c.fid_method = "eigh";
  Compare<float>(c);
}

TEST(MetricsReference, SingularCovariancesSqrtm) {
  RefCase c;
  c.n = 400;
  c.n_gt = 400;
  c.d = 512;
  c.seed = 10;
  c.diversity_times = 200;
  Compare<float>(c);
}

}  // namespace
}  // namespace comand::eval
