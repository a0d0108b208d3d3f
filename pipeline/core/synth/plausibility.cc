#include "pipeline/core/synth/plausibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glog/logging.h>

#include "pipeline/core/motion/feature_layout.h"

namespace comand::synth {

double LowestFootHeight(const RowMatrixXd& joints) {
  CHECK_EQ(joints.cols(), 66);
  double lowest = std::numeric_limits<double>::infinity();
  for (int j : kFootJoints)
    lowest = std::min(lowest, joints.col(3 * j + 1).minCoeff());
  return lowest;
}

RowMatrixXi ContactTransitions(const RowMatrixXi& frame_contacts) {
  CHECK_EQ(frame_contacts.cols(), 4);
  const Eigen::Index n = std::max<Eigen::Index>(0, frame_contacts.rows() - 1);
  RowMatrixXi out(n, 4);
  for (Eigen::Index t = 0; t < n; ++t) {
    for (int k = 0; k < 4; ++k) {
      out(t, k) =
          frame_contacts(t, k) != 0 && frame_contacts(t + 1, k) != 0 ? 1 : 0;
    }
  }
  return out;
}

RowMatrixXi DetectContacts(const RowMatrixXd& joints,
                           double max_height,
                           double max_sq_step) {
  CHECK_EQ(joints.cols(), 66);
  const Eigen::Index n = std::max<Eigen::Index>(0, joints.rows() - 1);
  RowMatrixXi out(n, 4);
  for (Eigen::Index t = 0; t < n; ++t) {
    for (int k = 0; k < 4; ++k) {
      const int c = 3 * kFootJoints[k];
      const Eigen::Vector3d a = joints.row(t).segment<3>(c).transpose();
      const Eigen::Vector3d b = joints.row(t + 1).segment<3>(c).transpose();
      const bool low = std::max(a.y(), b.y()) < max_height;
      out(t, k) = low && (b - a).squaredNorm() < max_sq_step ? 1 : 0;
    }
  }
  return out;
}

FootSlide MeasureFootSlide(const RowMatrixXd& joints,
                           const RowMatrixXi& transitions) {
  CHECK_EQ(joints.cols(), 66);
  CHECK_EQ(transitions.rows(), std::max<Eigen::Index>(0, joints.rows() - 1));
  FootSlide slide;
  double sum = 0.0;
  for (Eigen::Index t = 0; t < transitions.rows(); ++t) {
    for (int k = 0; k < 4; ++k) {
      if (transitions(t, k) == 0) continue;
      const int c = 3 * kFootJoints[k];
      const double dx = joints(t + 1, c) - joints(t, c);
      const double dz = joints(t + 1, c + 2) - joints(t, c + 2);
      const double d = std::sqrt(dx * dx + dz * dz);
      slide.max_m = std::max(slide.max_m, d);
      sum += d;
      ++slide.num_contacts;
    }
  }
  if (slide.num_contacts > 0)
    slide.mean_m = sum / static_cast<double>(slide.num_contacts);
  return slide;
}

double MaxRotation6dJump(const RowMatrixXf& features) {
  CHECK_EQ(features.cols(), motion::kFeatureDim);
  double jump = 0.0;
  for (Eigen::Index t = 1; t + 1 < features.rows(); ++t) {
    for (int j = 1; j < motion::kNumJoints; ++j) {
      const int c = motion::Rot6dIndex(j);
      const double d =
          (features.row(t + 1).segment<6>(c) - features.row(t).segment<6>(c))
              .cast<double>()
              .norm();
      jump = std::max(jump, d);
    }
  }
  return jump;
}

namespace {

// Whether bone j (parent → j) points within the cone of half-angle
// `margin` (rad) around the antiparallel of its raw offset.
bool NearAntiparallel(const RowMatrixXf& g,
                      Eigen::Index t,
                      int j,
                      double margin) {
  const int p = motion::kParents[j];
  const Eigen::Vector3d d =
      (g.row(t).segment<3>(3 * j) - g.row(t).segment<3>(3 * p))
          .cast<double>()
          .transpose();
  const auto& raw = motion::kRawOffsets[j];
  const double c = d.dot(Eigen::Vector3d(raw[0], raw[1], raw[2])) /
                   std::max(1e-12, d.norm());
  return c < -std::cos(margin);
}

// The bone whose rotation joint j's feature is relative to (§6.7): the
// previous bone of its chain, none for the first bones (relative to r).
int ChainPredecessor(int j) {
  return (j == 1 || j == 2 || j == 3 || j == 13 || j == 14)
             ? -1
             : motion::kParents[j];
}

}  // namespace

double MaxConditionedRotation6dJump(const RowMatrixXf& features,
                                    const RowMatrixXf& global_positions,
                                    double margin_deg) {
  CHECK_EQ(features.cols(), motion::kFeatureDim);
  CHECK_EQ(global_positions.cols(), 66);
  CHECK_EQ(global_positions.rows(), features.rows() + 1);
  const double margin = margin_deg * 3.14159265358979323846 / 180.0;
  auto singular = [&](Eigen::Index t, int j) {
    const int pre = ChainPredecessor(j);
    return NearAntiparallel(global_positions, t, j, margin) ||
           (pre > 0 && NearAntiparallel(global_positions, t, pre, margin));
  };
  double jump = 0.0;
  for (Eigen::Index t = 1; t + 1 < features.rows(); ++t) {
    for (int j = 1; j < motion::kNumJoints; ++j) {
      if (singular(t, j) || singular(t + 1, j)) continue;
      const int c = motion::Rot6dIndex(j);
      const double d =
          (features.row(t + 1).segment<6>(c) - features.row(t).segment<6>(c))
              .cast<double>()
              .norm();
      jump = std::max(jump, d);
    }
  }
  return jump;
}

Eigen::VectorXd ClipDescriptor(const RowMatrixXf& features) {
  CHECK_GT(features.rows(), 0);
  const Eigen::MatrixXd f = features.cast<double>();
  const Eigen::RowVectorXd mean = f.colwise().mean();
  const Eigen::RowVectorXd var =
      (f.rowwise() - mean).array().square().colwise().mean();
  Eigen::VectorXd d(2 * f.cols());
  d << mean.transpose(), var.transpose().array().sqrt().matrix();
  return d;
}

void NearestCentroid::Fit(const RowMatrixXd& x,
                          const std::vector<int>& labels,
                          int num_classes) {
  CHECK_EQ(x.rows(), static_cast<Eigen::Index>(labels.size()));
  CHECK_GT(x.rows(), 0);
  mean_ = x.colwise().mean();
  const Eigen::RowVectorXd var =
      (x.rowwise() - mean_).array().square().colwise().mean();
  scale_ = var.array().sqrt().max(1e-6).matrix();
  centroids_ = RowMatrixXd::Zero(num_classes, x.cols());
  std::vector<int> counts(num_classes, 0);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    CHECK(labels[i] >= 0 && labels[i] < num_classes);
    centroids_.row(labels[i]) += (x.row(i) - mean_).cwiseQuotient(scale_);
    ++counts[labels[i]];
  }
  for (int c = 0; c < num_classes; ++c) {
    CHECK_GT(counts[c], 0) << "class " << c << " has no training clip";
    centroids_.row(c) /= counts[c];
  }
}

int NearestCentroid::Predict(const Eigen::VectorXd& descriptor) const {
  const Eigen::RowVectorXd z =
      (descriptor.transpose() - mean_).cwiseQuotient(scale_);
  Eigen::Index best = 0;
  (centroids_.rowwise() - z).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

double NearestCentroid::Accuracy(const RowMatrixXd& x,
                                 const std::vector<int>& labels) const {
  CHECK_EQ(x.rows(), static_cast<Eigen::Index>(labels.size()));
  int correct = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    correct += Predict(x.row(i).transpose()) == labels[i] ? 1 : 0;
  }
  return x.rows() > 0
             ? static_cast<double>(correct) / static_cast<double>(x.rows())
             : 0.0;
}

}  // namespace comand::synth
