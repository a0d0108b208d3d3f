#pragma once
// Plausibility measures of a clip and the action-classifier oracle, used by
// the tests and the closing report of the synthetic source.
//
// Joint arrays are [T, 66] f64 row-major (joint j of frame t at columns
// 3j..3j+2), metres, Y up, the floor at y = 0. Features are the [T − 1, 263]
// f32 HumanML3D features of motion::ExtractFeatures.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"

namespace comand::synth {

// Foot joints in the order of the contact columns: left ankle (7), left foot
// (10), right ankle (8), right foot (11).
constexpr int kFootJoints[4] = {7, 10, 8, 11};

// Lowest y (m) of the foot joints 7, 8, 10, 11 over every frame.
double LowestFootHeight(const RowMatrixXd& joints);

// Frame contacts [T, 4] (nonzero = planted) → transition contacts [T − 1, 4]:
// t → t+1 is a contact when the joint is planted in both frames.
RowMatrixXi ContactTransitions(const RowMatrixXi& frame_contacts);

// Detected contacts [T − 1, 4] in the HumanML3D manner (§6.5) plus a
// height gate: t → t+1 is a contact when the joint is below `max_height`
// (m) in both frames and moves less than sqrt(max_sq_step) m.
RowMatrixXi DetectContacts(const RowMatrixXd& joints,
                           double max_height = 0.05,
                           double max_sq_step = 0.002);

struct FootSlide {
  double max_m = 0.0;        // largest horizontal step of a contact (m/frame)
  double mean_m = 0.0;       // mean over contacts (m/frame)
  int64_t num_contacts = 0;  // joint-transitions counted
};
// Horizontal (xz) displacement per frame of each foot joint over the
// transitions flagged in `transitions` [T − 1, 4].
FootSlide MeasureFootSlide(const RowMatrixXd& joints,
                           const RowMatrixXi& transitions);

// Largest frame-to-frame change of a joint's 6D rotation: the max over
// joints 1..21 and rows t ≥ 1 of ‖F[t+1, 6D_j] − F[t, 6D_j]‖₂ (dims 67–192).
// The change from row 0 to row 1 is skipped: HumanML3D forces r[0] to the
// identity (quirk Q2), so that step measures the heading, not the motion.
double MaxRotation6dJump(const RowMatrixXf& features);

// The same, leaving out a joint's step wherever the representation itself
// is singular: HumanML3D's rotation of bone j is qbetween(raw_offset[j],
// bone direction) composed with the inverse of its chain predecessor's, and
// qbetween's axis is undefined when the direction is antiparallel to the
// raw offset (an arm raised straight up, a foot or hip facing back along
// the frame-0 heading), so nearby the 6D turns by large amounts for tiny
// motions. A step t → t+1 of joint j is skipped when bone j or its
// predecessor is within `margin_deg` of antiparallel in frame t or t+1.
// `global_positions` [T, 66] are the floored, frame-0-facing positions the
// features were computed from (FeatureExtras::global_positions); T − 1 =
// features.rows().
double MaxConditionedRotation6dJump(const RowMatrixXf& features,
                                    const RowMatrixXf& global_positions,
                                    double margin_deg = 30.0);

// Clip descriptor [2·263]: the per-dimension mean over frames, then the
// per-dimension standard deviation (population), accumulated in double.
Eigen::VectorXd ClipDescriptor(const RowMatrixXf& features);

// Nearest-centroid classifier on z-scored descriptors (training mean and
// std per dimension; std floored at 1e-6).
class NearestCentroid {
 public:
  // descriptors [N, D] (row = clip); labels in [0, num_classes), every class
  // present.
  void Fit(const RowMatrixXd& descriptors,
           const std::vector<int>& labels,
           int num_classes);
  // Class whose centroid is nearest (Euclidean) to the z-scored descriptor.
  int Predict(const Eigen::VectorXd& descriptor) const;
  // Share of rows of `descriptors` predicted as their label.
  double Accuracy(const RowMatrixXd& descriptors,
                  const std::vector<int>& labels) const;

 private:
  Eigen::RowVectorXd mean_, scale_;
  RowMatrixXd centroids_;  // [num_classes, D], z-scored
};

}  // namespace comand::synth
