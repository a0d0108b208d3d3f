// `comand metrics` (architecture.md §2): the metric math of
// evaluation.md §5 on given embeddings, one JSON object on stdout.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "eval/metrics.h"
#include "eval/protocol.h"
#include "pipeline/cli/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"

namespace comand {
namespace {

struct MetricsArgs {
  std::string text, motion, gt;
  uint32_t seed = 0;
  int64_t diversity_times = 0;  // 0: min(300, floor(N / 2)) (§11.2)
  int threads = 0;
};

// A float32 or float64 [N, D] array, checked to be finite.
struct Embeddings {
  std::string path;
  NpyArray array;
  int64_t rows() const { return array.shape[0]; }
  int64_t cols() const { return array.shape[1]; }
};

Embeddings ReadEmbeddings(const std::string& path) {
  Embeddings e{path, ReadNpy(path)};
  const NpyArray& a = e.array;
  if (a.dtype != DType::kFloat32 && a.dtype != DType::kFloat64) {
    throw InputError(
        path,
        "dtype",
        std::string("expected float32 or float64, got ") + DTypeName(a.dtype));
  }
  if (a.shape.size() != 2 || a.shape[1] < 1) {
    throw InputError(
        path,
        "",
        "expected embeddings of shape [N, D], got " + ShapeString(a.shape));
  }
  for (int64_t i = 0; i < a.NumElements(); ++i) {
    const double v =
        a.dtype == DType::kFloat32 ? a.Data<float>()[i] : a.Data<double>()[i];
    if (!std::isfinite(v)) {
      throw InputError(path,
                       "",
                       "non-finite value (NaN or inf) at row " +
                           std::to_string(i / a.shape[1]) + ", column " +
                           std::to_string(i % a.shape[1]));
    }
  }
  return e;
}

template <typename Scalar>
eval::RowMatrix<Scalar> ToMatrix(const Embeddings& e) {
  eval::RowMatrix<Scalar> m(e.rows(), e.cols());
  if (e.array.dtype == DType::kFloat32) {
    const float* p = e.array.Data<float>();
    for (int64_t i = 0; i < m.size(); ++i) m.data()[i] = p[i];
  } else {
    const double* p = e.array.Data<double>();
    for (int64_t i = 0; i < m.size(); ++i) {
      m.data()[i] = static_cast<Scalar>(p[i]);
    }
  }
  return m;
}

template <typename Scalar>
eval::PassResult Evaluate(const Embeddings& text,
                          const Embeddings& motion,
                          const Embeddings* gt,
                          int64_t diversity_times,
                          const MetricsArgs& a) {
  const eval::RowMatrix<Scalar> t = ToMatrix<Scalar>(text);
  const eval::RowMatrix<Scalar> m = ToMatrix<Scalar>(motion);
  eval::RowMatrix<Scalar> g;
  if (gt != nullptr) g = ToMatrix<Scalar>(*gt);
  return eval::EvaluatePass<Scalar>(t,
                                    m,
                                    gt != nullptr ? &g : nullptr,
                                    eval::kEvalPool,
                                    diversity_times,
                                    a.seed,
                                    a.threads);
}

void CheckInputs(const Embeddings& text,
                 const Embeddings& motion,
                 const Embeddings* gt) {
  if (motion.array.shape != text.array.shape) {
    throw InputError(motion.path,
                     "",
                     "expected the shape of --text " + text.path + ", " +
                         ShapeString(text.array.shape) + ", got " +
                         ShapeString(motion.array.shape));
  }
  if (text.rows() < eval::kEvalPool) {
    throw InputError(
        text.path,
        "",
        "R-precision needs at least " + std::to_string(eval::kEvalPool) +
            " rows (one block), got " + std::to_string(text.rows()));
  }
  if (gt != nullptr && gt->cols() != motion.cols()) {
    throw InputError(gt->path,
                     "",
                     "expected " + std::to_string(motion.cols()) +
                         " columns like --motion, got " +
                         ShapeString(gt->array.shape));
  }
  if (gt != nullptr && gt->rows() < 2) {
    throw InputError(gt->path,
                     "",
                     "FID and Diversity need at least 2 rows, got " +
                         std::to_string(gt->rows()));
  }
}

void DoMetrics(const MetricsArgs& a) {
  const Embeddings text = ReadEmbeddings(a.text);
  const Embeddings motion = ReadEmbeddings(a.motion);
  std::unique_ptr<Embeddings> gt;
  if (!a.gt.empty()) gt = std::make_unique<Embeddings>(ReadEmbeddings(a.gt));
  CheckInputs(text, motion, gt.get());
  int64_t times = 0;
  if (gt != nullptr) {
    const int64_t n = std::min(motion.rows(), gt->rows());
    times = a.diversity_times > 0 ? a.diversity_times : eval::DiversityTimes(n);
    if (times > n) {
      throw InputError(a.diversity_times > 0 ? "--diversity-times" : a.gt,
                       "",
                       "cannot draw " + std::to_string(times) +
                           " Diversity pairs from " + std::to_string(n) +
                           " rows");
    }
  }
  // Working precision: float32 unless an input is float64 (then all are
  // promoted, as numpy would).
  bool single = text.array.dtype == DType::kFloat32 &&
                motion.array.dtype == DType::kFloat32;
  if (gt != nullptr) single = single && gt->array.dtype == DType::kFloat32;
  eval::PassResult r;
  try {
    r = single ? Evaluate<float>(text, motion, gt.get(), times, a)
               : Evaluate<double>(text, motion, gt.get(), times, a);
  } catch (const InputError& e) {
    // The FID guards: name the files the covariances came from.
    throw InputError(a.motion + " / " + a.gt, e.field(), e.problem());
  }
  Json out;
  const eval::MatchingResult& mr = r.matching;
  out["r_precision"] = {
      mr.r_precision[0], mr.r_precision[1], mr.r_precision[2]};
  out["matching_score"] = mr.matching_score;
  out["hits"] = {mr.hits[0], mr.hits[1], mr.hits[2]};
  out["n_rows"] = mr.n_rows;
  out["n_evaluated"] = mr.n_evaluated;
  out["pool"] = mr.pool;
  out["dtype"] = single ? "float32" : "float64";
  if (r.has_gt) {
    out["fid"] = r.fid;
    out["diversity"] = r.diversity;
    out["diversity_gt"] = r.diversity_gt;
    out["diversity_times"] = r.diversity_times;
    out["seed"] = a.seed;
  }
  std::cout << out.dump(2) << std::endl;
}

}  // namespace

void AddMetricsCommand(CLI::App* app) {
  auto args = std::make_shared<MetricsArgs>();
  CLI::App* sub = app->add_subcommand(
      "metrics", "Metric math on given embeddings (JSON on stdout)");
  sub->add_option("--text", args->text, "Text embeddings .npy [N, D]")
      ->required();
  sub->add_option("--motion",
                  args->motion,
                  "Motion embeddings .npy [N, D], row i paired with text row i")
      ->required();
  sub->add_option("--gt",
                  args->gt,
                  "Ground-truth motion embeddings .npy [Ng, D]: adds fid and "
                  "diversity");
  sub->add_option(
      "--seed", args->seed, "Seed of the Diversity draws (std::mt19937)");
  sub->add_option("--diversity-times",
                  args->diversity_times,
                  "Diversity pairs (default min(300, N / 2))");
  sub->add_option("--threads", args->threads, "Threads (0: all cores)");
  sub->callback([args] { DoMetrics(*args); });
}

}  // namespace comand
