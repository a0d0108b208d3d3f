#pragma once
// Feature normalisation statistics (humanml3d-format.md §10): computing
// Mean/Std the way cal_mean_variance does, loading Mean.npy/Std.npy and the
// text-to-motion evaluator's statistics, and mapping between the spaces.
// All vectors are [263], indexed like the features (feature_layout.h).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"

namespace comand::motion {

// Dataset statistics, as Mean.npy / Std.npy (float32).
struct MeanStd {
  Eigen::VectorXf mean;  // [263] f32
  // [263] f32, > 0, constant within each of the 7 feature groups.
  Eigen::VectorXf std;
};

// The evaluator networks' statistics (evaluator_mean.npy / evaluator_std.npy,
// MDM's t2m_mean/t2m_std), float64. Not the same as MeanStd (§10).
struct EvaluatorMeanStd {
  Eigen::VectorXd mean;  // [263] f64
  Eigen::VectorXd std;   // [263] f64, > 0
};

// What ComputeMeanStd / MeanStdAccumulator used and skipped.
struct MeanStdSummary {
  int64_t num_clips = 0;   // clips used
  int64_t num_frames = 0;  // frames used (rows over the used clips)
  // 0-based indices (in input order) of the clips skipped for NaN/inf.
  std::vector<int64_t> skipped;
};

// Streaming form of cal_mean_variance (§10) for datasets too large to hold
// at once (HumanML3D: 4.1 M frames × 263 f32 ≈ 4.3 GB). Add() clips one at a
// time; each clip's mean and sum of squared deviations are merged in float64
// (Chan et al.), so the result matches a two-pass computation over the
// concatenation to ~1e-15 relative, however the frames are split into clips.
class MeanStdAccumulator {
 public:
  MeanStdAccumulator();
  // Adds `clip` [T, 263] f32 as clip number summary().num_clips +
  // summary().skipped.size(). A clip holding any NaN or inf is skipped and
  // recorded (quirk Q6: 007975 and M007975); returns false then. Throws
  // InputError(source, "features", ...) unless the clip has 263 columns.
  bool Add(const RowMatrixXf& clip, const std::string& source = "");
  // Mean = per-dim mean; Std = per-dim population std (ddof 0) replaced
  // within each feature group by the group's mean std; rounded to float32.
  // Throws InputError(source, "features", ...) when no frame was added.
  MeanStd Finish(const std::string& source = "") const;
  const MeanStdSummary& summary() const { return summary_; }

 private:
  MeanStdSummary summary_;
  int64_t num_seen_ = 0;  // clips passed to Add, skipped ones included
  Eigen::VectorXd mean_;  // [263] running mean
  Eigen::VectorXd m2_;    // [263] running sum of squared deviations
};

// cal_mean_variance (§10) over in-memory clips [T_i, 263] f32: every clip
// holding a NaN or inf is skipped (indices in summary->skipped), then Mean
// and Std as MeanStdAccumulator::Finish. Throws InputError(source,
// "features", ...) for a clip whose width is not 263, or when no usable frame
// remains.
MeanStd ComputeMeanStd(const std::vector<RowMatrixXf>& clips,
                       MeanStdSummary* summary = nullptr,
                       const std::string& source = "");

// Reads <dir>/Mean.npy and <dir>/Std.npy: shape (263,), float32 or float64
// (stored as float32), finite, Std > 0. Throws InputError naming the file.
MeanStd LoadMeanStd(const std::string& dir);

// Reads <dir>/evaluator_mean.npy and <dir>/evaluator_std.npy as float64 with
// the same checks as LoadMeanStd.
EvaluatorMeanStd LoadEvaluatorMeanStd(const std::string& dir);

// (x − Mean) / Std row by row: [T, 263] → [T, 263] f32. CHECK-fails unless
// features has 263 columns (callers validate file data first).
RowMatrixXf Normalize(const RowMatrixXf& features, const MeanStd& stats);
// x · Std + Mean: the inverse of Normalize.
RowMatrixXf Denormalize(const RowMatrixXf& normalized, const MeanStd& stats);

// Model-normalised features to evaluator input, as MDM's evaluation does:
// x_eval = (x · Std + Mean − evaluator_mean) / evaluator_std, computed in
// float64 and rounded to float32. [T, 263] → [T, 263]; the evaluator itself
// drops dims 259–262.
RowMatrixXf NormalizedToEvaluator(const RowMatrixXf& normalized,
                                  const MeanStd& stats,
                                  const EvaluatorMeanStd& evaluator);
// Raw (unnormalised) features to evaluator input: (x − evaluator_mean) /
// evaluator_std.
RowMatrixXf FeaturesToEvaluator(const RowMatrixXf& features,
                                const EvaluatorMeanStd& evaluator);

}  // namespace comand::motion
