#pragma once
// The metric math of the HumanML3D text-to-motion evaluation
// (../shared/docs/evaluation.md §5, reference ../shared/bench/metrics_ref.py):
// R-precision top-1/2/3 and matching score over pools of consecutive rows,
// FID, Diversity, MultiModality, and the mean / 95% interval over
// replications. Torch-free; the evaluator networks live in eval/torch/.
//
// Embeddings are [N, D] row-major matrices, row i = sample i, float32 (the
// evaluator's output) or float64. The "working precision" of every function
// is the input's scalar type, as the reference's `native` mode: with float32
// input the distances are float32, exactly as the official evaluator's
// numpy code computes them (§5.10); covariances and the matrix square root
// are always float64.
//
// Input problems (shapes, NaN, too few rows) throw InputError with source
// "eval" and the function's name as the field; callers that know the file
// (comand metrics, the evaluate stage) check their inputs first.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "eval/legacy_random.h"

namespace comand::eval {

template <typename Scalar>
using RowMatrix =
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kEvalPool = 32;            // R-precision block (§5.1, §5.3)
constexpr int kTopK = 3;                 // top-1, top-2, top-3
constexpr int kDiversityTimes = 300;     // official Diversity pairs (§5.6)
constexpr int kMmTimes = 10;             // MultiModality pairs (§5.7)
constexpr double kFidEpsilon = 1e-6;     // diagonal offset of FID guard 1
constexpr double kImagTolerance = 1e-3;  // FID guard 2
constexpr double kCiZ = 1.96;            // 95% normal quantile (§5.8)

// ---------------------------------------------------------------------------
// R-precision and matching score (§5.3, §5.4)
// ---------------------------------------------------------------------------

struct MatchingResult {
  int64_t n_rows = 0;        // N, rows given
  int64_t pool = kEvalPool;  // block size used
  int64_t n_blocks = 0;      // floor(N / pool); a trailing partial block is
                             // dropped, as the loaders' drop_last does
  int64_t n_evaluated = 0;   // n_blocks * pool
  std::array<int64_t, kTopK> hits{};  // cumulative: hits[k] = own motion in
                                      // the k+1 nearest
  std::array<double, kTopK> r_precision{};  // hits / n_evaluated
  double matching_score = 0.0;              // mean distance text_i <-> motion_i
};

// Text -> motion retrieval in consecutive blocks of `pool` rows in row
// order: inside a block, D[i, j] = sqrt((-2 t_i.m_j + |t_i|^2) + |m_j|^2) in
// Scalar without clamping; the rank of the own motion is the number of
// motions strictly closer (ties count for the own motion; a NaN own
// distance ranks last; NaN elsewhere never counts as closer), exactly as
// metrics_ref._rank_of_own. The matching score sums each block's trace in
// Scalar and the blocks in double. Blocks run in parallel on `threads`
// (0 = all cores); the result does not depend on the thread count.
// Throws InputError unless text and motion are both [N, D] with N >= pool.
template <typename Scalar>
MatchingResult RPrecisionAndMatching(const RowMatrix<Scalar>& text,
                                     const RowMatrix<Scalar>& motion,
                                     int pool = kEvalPool,
                                     int threads = 0);

// ---------------------------------------------------------------------------
// FID (§5.5)
// ---------------------------------------------------------------------------

// A Gaussian fitted to [N, D] embeddings.
struct Gaussian {
  // Mean in the working precision, stored as double: for float32 input it
  // is numpy's float32 mean (rows summed one after another in float32, then
  // divided by N in float32), bit for bit.
  Eigen::VectorXd mean;
  bool single_precision_mean = false;  // mean holds float32 values
  Eigen::MatrixXd cov;  // [D, D] unbiased (N - 1) covariance in float64,
                        // computed as a symmetric rank-N update (SYRK)
  int64_t n = 0;        // samples
};

// Fits mean and covariance. Throws InputError for N < 2 or non-finite data.
// `threads` (0 = all cores) sets the BLAS threads for the call; the result
// is the same for 1 and 2 threads.
template <typename Scalar>
Gaussian FitGaussian(const RowMatrix<Scalar>& acts, int threads = 0);

// How the trace term of one Frechet distance was obtained.
struct FidDetails {
  double mean_term = 0.0;        // |mu_gt - mu_gen|^2
  double trace_gt = 0.0;         // tr S_gt
  double trace_gen = 0.0;        // tr S_gen
  double trace_sqrt = 0.0;       // tr (S_gt S_gen)^(1/2)
  bool cholesky = false;         // S_gt = L L^T was used (else eigh of S_gt)
  bool epsilon_retry = false;    // guard 1 fired (eps added to diagonals)
  int negative_eigenvalues = 0;  // clipped to 0 (guard 2's real part)
  double min_eigenvalue = 0.0;   // of the symmetric similar matrix
};

// Returns tr((S1 S2)^(1/2)) for symmetric positive semi-definite S1, S2.
// S1 S2 is similar to the symmetric PSD matrix M = L^T S2 L when
// S1 = L L^T (Cholesky), or M = A S2 A with A = S1^(1/2) from a symmetric
// eigendecomposition when S1 is not positive definite (evaluation.md §5.5:
// the recommended route; metrics_ref._trace_sqrt_eigh). The principal
// root's trace is then sum_k sqrt(lambda_k(M)); no general sqrtm is needed.
// The reference's guards, mapped to this route:
//  1. non-finite eigenvalues: retry once with kFidEpsilon added to both
//     diagonals (no second check, like the reference);
//  2. negative eigenvalues are rounding residue: their principal roots are
//     imaginary, and keeping the real part (as the reference does) makes
//     them contribute 0, so they are clipped; one below
//     -kImagTolerance^2 (an imaginary root part above kImagTolerance) is
//     rejected with InputError, as the reference rejects a large imaginary
//     diagonal.
double TraceSqrtProduct(const Eigen::MatrixXd& s1,
                        const Eigen::MatrixXd& s2,
                        FidDetails* details = nullptr,
                        int threads = 0);

// FID = |mu_gt - mu_gen|^2 + tr S_gt + tr S_gen - 2 tr (S_gt S_gen)^(1/2),
// ground truth first as in the official call; not clamped (tiny negative
// values are possible for identical sets). With two float32 means the
// difference is taken in float32, as numpy does; its square is summed in
// double.
double FrechetDistance(const Gaussian& gt,
                       const Gaussian& gen,
                       FidDetails* details = nullptr,
                       int threads = 0);

// FitGaussian on both sets, then FrechetDistance(gt, gen).
template <typename Scalar>
double Fid(const RowMatrix<Scalar>& gt,
           const RowMatrix<Scalar>& gen,
           FidDetails* details = nullptr,
           int threads = 0);

// ---------------------------------------------------------------------------
// Diversity and MultiModality (§5.6, §5.7), with numpy's legacy draws
// ---------------------------------------------------------------------------

// Mean over `times` pairs of |a[first[p]] - a[second[p]]|, the two index
// lists drawn one after the other from `rng`, each rng->Choice(N, times)
// (without replacement). Distances in Scalar, their mean in double.
// Requires 1 <= times <= N (the official code also asserts N > 300 for
// times 300; this project's rule is DiversityTimes() in protocol.h).
template <typename Scalar>
double Diversity(const RowMatrix<Scalar>& acts,
                 int64_t times,
                 LegacyRandomState* rng);

// MultiModality of [n_texts * repeats, D] embeddings, row t * repeats + r
// = repeat r of text t. One pair of repeat-index lists (each
// rng->Choice(repeats, times)) is shared by all texts; the result is the
// mean of the n_texts * times distances. Requires times < repeats, as the
// reference does.
template <typename Scalar>
double MultiModality(const RowMatrix<Scalar>& acts,
                     int64_t repeats,
                     int64_t times,
                     LegacyRandomState* rng);

// ---------------------------------------------------------------------------
// Replications (§5.8)
// ---------------------------------------------------------------------------

struct MeanInterval {
  double mean = 0.0;
  double ci = 0.0;  // kCiZ * population std (ddof 0) / sqrt(n)
};

// Mean and 95% interval of one metric over its replications, exactly as
// get_metric_statistics / metrics_ref.mean_and_interval. Throws InputError
// on an empty list.
MeanInterval MeanAndInterval(const std::vector<double>& values);

// Element-wise for vector metrics (R-precision top-1/2/3): values[r][k].
std::vector<MeanInterval> MeanAndIntervalEach(
    const std::vector<std::vector<double>>& values);

// ---------------------------------------------------------------------------
// One pass: what `comand metrics` prints
// ---------------------------------------------------------------------------

struct PassResult {
  MatchingResult matching;
  bool has_gt = false;
  double fid = 0.0;  // FID(gt, motion)
  FidDetails fid_details;
  int64_t diversity_times = 0;
  double diversity = 0.0;     // of motion
  double diversity_gt = 0.0;  // of gt
};

// R-precision and matching on (text, motion) with `pool`; with a non-null
// gt also FID(gt, motion) and Diversity of motion then of gt, both drawn
// from one LegacyRandomState(seed) in that order (metrics_ref.evaluate).
template <typename Scalar>
PassResult EvaluatePass(const RowMatrix<Scalar>& text,
                        const RowMatrix<Scalar>& motion,
                        const RowMatrix<Scalar>* gt,
                        int pool,
                        int64_t diversity_times,
                        uint32_t seed,
                        int threads = 0);

}  // namespace comand::eval
