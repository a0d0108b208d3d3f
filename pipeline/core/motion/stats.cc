#include "pipeline/core/motion/stats.h"

#include <cmath>
#include <sstream>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/npy_io.h"

namespace comand::motion {
namespace {

// Reads one [263] statistics vector and checks it (positive when `is_std`).
std::vector<double> ReadStatVector(const std::string& path, bool is_std) {
  std::vector<double> v =
      ReadNpyAsDouble(path, {kFeatureDim}, /*require_finite=*/true, nullptr);
  if (is_std) {
    for (int i = 0; i < kFeatureDim; ++i) {
      if (!(v[i] > 0.0)) {
        std::ostringstream msg;
        msg << "expected every std > 0, got " << v[i] << " at dim " << i;
        throw InputError(path, "", msg.str());
      }
    }
  }
  return v;
}

std::string JoinPath(const std::string& dir, const char* name) {
  return dir.empty() || dir.back() == '/' ? dir + name : dir + "/" + name;
}

void CheckWidth(const RowMatrixXf& m) {
  CHECK_EQ(m.cols(), kFeatureDim) << "features must be [T, 263]";
}

}  // namespace

MeanStdAccumulator::MeanStdAccumulator()
    : mean_(Eigen::VectorXd::Zero(kFeatureDim)),
      m2_(Eigen::VectorXd::Zero(kFeatureDim)) {}

bool MeanStdAccumulator::Add(const RowMatrixXf& clip,
                             const std::string& source) {
  if (clip.cols() != kFeatureDim) {
    throw InputError(source,
                     "features",
                     "clip " + std::to_string(num_seen_) +
                         ": expected shape [T, 263], got [" +
                         std::to_string(clip.rows()) + ", " +
                         std::to_string(clip.cols()) + "]");
  }
  const int64_t index = num_seen_++;
  if (!clip.allFinite()) {
    summary_.skipped.push_back(index);
    return false;
  }
  if (clip.rows() == 0) return true;
  // Two passes over the clip, then Chan's merge into the running totals.
  const RowMatrixXd x = clip.cast<double>();
  const Eigen::VectorXd clip_mean = x.colwise().mean().transpose();
  const Eigen::VectorXd clip_m2 = (x.rowwise() - clip_mean.transpose())
                                      .array()
                                      .square()
                                      .colwise()
                                      .sum()
                                      .matrix()
                                      .transpose();
  const double na = static_cast<double>(summary_.num_frames);
  const double nb = static_cast<double>(clip.rows());
  const double n = na + nb;
  const Eigen::VectorXd delta = clip_mean - mean_;
  mean_ += delta * (nb / n);
  m2_ += clip_m2 + delta.cwiseProduct(delta) * (na * nb / n);
  summary_.num_clips += 1;
  summary_.num_frames += clip.rows();
  return true;
}

MeanStd MeanStdAccumulator::Finish(const std::string& source) const {
  if (summary_.num_frames == 0) {
    throw InputError(source,
                     "features",
                     "no finite frames to compute Mean/Std from (" +
                         std::to_string(num_seen_) + " clips, " +
                         std::to_string(summary_.skipped.size()) +
                         " skipped for NaN/inf)");
  }
  const Eigen::VectorXd std =
      (m2_ / static_cast<double>(summary_.num_frames)).cwiseSqrt();
  MeanStd stats;
  stats.mean = mean_.cast<float>();
  stats.std.resize(kFeatureDim);
  for (const FeatureGroup& group : kFeatureGroups) {
    const int size = group.end - group.begin;
    const double group_std = std.segment(group.begin, size).mean();
    stats.std.segment(group.begin, size)
        .setConstant(static_cast<float>(group_std));
  }
  return stats;
}

MeanStd ComputeMeanStd(const std::vector<RowMatrixXf>& clips,
                       MeanStdSummary* summary,
                       const std::string& source) {
  MeanStdAccumulator accumulator;
  for (const RowMatrixXf& clip : clips) accumulator.Add(clip, source);
  MeanStd stats = accumulator.Finish(source);
  if (summary != nullptr) *summary = accumulator.summary();
  return stats;
}

MeanStd LoadMeanStd(const std::string& dir) {
  const std::vector<double> mean =
      ReadStatVector(JoinPath(dir, "Mean.npy"), false);
  const std::vector<double> std =
      ReadStatVector(JoinPath(dir, "Std.npy"), true);
  MeanStd stats;
  stats.mean =
      Eigen::Map<const Eigen::VectorXd>(mean.data(), kFeatureDim).cast<float>();
  stats.std =
      Eigen::Map<const Eigen::VectorXd>(std.data(), kFeatureDim).cast<float>();
  return stats;
}

EvaluatorMeanStd LoadEvaluatorMeanStd(const std::string& dir) {
  const std::vector<double> mean =
      ReadStatVector(JoinPath(dir, "evaluator_mean.npy"), false);
  const std::vector<double> std =
      ReadStatVector(JoinPath(dir, "evaluator_std.npy"), true);
  EvaluatorMeanStd stats;
  stats.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), kFeatureDim);
  stats.std = Eigen::Map<const Eigen::VectorXd>(std.data(), kFeatureDim);
  return stats;
}

RowMatrixXf Normalize(const RowMatrixXf& features, const MeanStd& stats) {
  CheckWidth(features);
  return ((features.rowwise() - stats.mean.transpose()).array().rowwise() /
          stats.std.transpose().array())
      .matrix();
}

RowMatrixXf Denormalize(const RowMatrixXf& normalized, const MeanStd& stats) {
  CheckWidth(normalized);
  return ((normalized.array().rowwise() * stats.std.transpose().array())
              .matrix()
              .rowwise() +
          stats.mean.transpose());
}

RowMatrixXf NormalizedToEvaluator(const RowMatrixXf& normalized,
                                  const MeanStd& stats,
                                  const EvaluatorMeanStd& evaluator) {
  CheckWidth(normalized);
  const Eigen::ArrayXd scale = stats.std.cast<double>().array();
  const Eigen::ArrayXd mean = stats.mean.cast<double>().array();
  RowMatrixXd x(normalized.rows(), kFeatureDim);
  for (Eigen::Index t = 0; t < x.rows(); ++t) {
    const Eigen::ArrayXd v =
        normalized.row(t).transpose().cast<double>().array();
    x.row(t) =
        ((v * scale + mean - evaluator.mean.array()) / evaluator.std.array())
            .transpose();
  }
  return x.cast<float>();
}

RowMatrixXf FeaturesToEvaluator(const RowMatrixXf& features,
                                const EvaluatorMeanStd& evaluator) {
  CheckWidth(features);
  RowMatrixXd x = features.cast<double>();
  x = (x.rowwise() - evaluator.mean.transpose()).array().rowwise() /
      evaluator.std.transpose().array();
  return x.cast<float>();
}

}  // namespace comand::motion
