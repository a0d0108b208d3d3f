#include "stages/clusters/cluster_features.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "stages/clusters/pca.h"
#include "stages/ingest/motion_store.h"
#include "stages/windows/windows.h"

namespace comand::clusters {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr float kMinFrequency = 1e-6f;  // Hz: log F stays finite

bool AllSet(const std::vector<uint8_t>& fit) {
  return std::all_of(fit.begin(), fit.end(), [](uint8_t f) { return f != 0; });
}

RowMatrixXf FitRowsOf(const RowMatrixXf& x, const std::vector<uint8_t>& fit) {
  int64_t n = 0;
  for (uint8_t f : fit) n += f ? 1 : 0;
  RowMatrixXf out(n, x.cols());
  for (int64_t i = 0, r = 0; i < x.rows(); ++i) {
    if (fit[i]) out.row(r++) = x.row(i);
  }
  return out;
}

}  // namespace

Latents ReadLatents(const std::string& path) {
  Hdf5Reader r(path);
  Latents l;
  l.afb = r.ReadMatrixF32("/afb", -1);
  l.phase = r.ReadMatrixF32("/phase", l.afb.cols() / 3);
  l.motion = r.ReadI32("/window_motion", {l.afb.rows()});
  l.centre = r.ReadI32("/window_centre", {l.afb.rows()});
  return l;
}

const std::vector<std::string>& FeatureKinds() {
  static const std::vector<std::string> kinds = {
      "afb", "afb_phase", "pca_raw", "mean_std", "afb_speed", "mean_std_pca"};
  return kinds;
}

bool IsAfbFamily(const std::string& kind) {
  return kind == "afb" || kind == "afb_speed" || kind == "afb_phase";
}

int64_t FeatureDims(const std::string& kind, int64_t channels) {
  if (kind == "afb_phase") return 5 * channels;
  if (kind == "mean_std") return 2 * stages::kMotionFeatureDims;
  return 3 * channels;
}

void Standardise(RowMatrixXf* x, const std::vector<uint8_t>& fit) {
  RowMatrixXf subset;
  const RowMatrixXf* stats = x;
  if (!AllSet(fit)) {
    subset = FitRowsOf(*x, fit);
    stats = &subset;
  }
  const Eigen::RowVectorXd mean = stats->cast<double>().colwise().mean();
  const Eigen::RowVectorXd var = (stats->cast<double>().rowwise() - mean)
                                     .array()
                                     .square()
                                     .colwise()
                                     .mean();
  for (Eigen::Index c = 0; c < x->cols(); ++c) {
    const double s = std::max(std::sqrt(var[c]), 1e-12);
    x->col(c) = ((x->col(c).cast<double>().array() - mean[c]) / s)
                    .cast<float>()
                    .matrix();
  }
}

FeatureBuilder::FeatureBuilder(const stages::MotionStore& store,
                               const Latents& latents,
                               const std::vector<int64_t>& rows,
                               const std::vector<uint8_t>& fit,
                               int window_length)
    : store_(store),
      latents_(latents),
      rows_(rows),
      fit_(fit),
      window_length_(window_length) {}

RowMatrixXf FeatureBuilder::Build(const std::string& kind,
                                  const std::string& frequency) {
  if (IsAfbFamily(kind)) return AfbFamily(kind, frequency);
  if (kind == "mean_std") return MeanStd();
  if (kind == "pca_raw") return Pca(Raw(), kind);
  RowMatrixXf ms = MeanStd();  // mean_std_pca
  Standardise(&ms, fit_);
  return Pca(ms, kind);
}

RowMatrixXf FeatureBuilder::AfbFamily(const std::string& kind,
                                      const std::string& frequency) const {
  const int64_t n = static_cast<int64_t>(rows_.size()),
                c = latents_.phase.cols();
  const bool log = frequency == "log";
  RowMatrixXf x(n, FeatureDims(kind, c));
  for (int64_t i = 0; i < n; ++i) {
    const int64_t w = rows_[i];
    x.row(i).head(3 * c) = latents_.afb.row(w);
    for (int64_t j = 0; j < c; ++j) {
      const float a = latents_.afb(w, j), f = latents_.afb(w, c + j);
      const float ff = log ? std::log(std::max(f, kMinFrequency)) : f;
      x(i, c + j) = kind == "afb_speed" ? a * ff : ff;
      if (kind != "afb_phase") continue;
      x(i, 3 * c + j) =
          static_cast<float>(std::sin(kTwoPi * latents_.phase(w, j)));
      x(i, 4 * c + j) =
          static_cast<float>(std::cos(kTwoPi * latents_.phase(w, j)));
    }
  }
  return x;
}

// Per dimension of the 67-d window its mean and population std.
RowMatrixXf FeatureBuilder::MeanStd() {
  const RowMatrixXf& raw = Raw();
  const int d = stages::kMotionFeatureDims, tw = window_length_;
  RowMatrixXf x(raw.rows(), 2 * d);
  for (Eigen::Index i = 0; i < raw.rows(); ++i) {
    for (int k = 0; k < d; ++k) {
      const Eigen::ArrayXf v =
          raw.row(i).segment(k * tw, tw).transpose().array();
      x(i, k) = v.mean();
      x(i, d + k) = std::sqrt((v - v.mean()).square().mean());
    }
  }
  return x;
}

RowMatrixXf FeatureBuilder::Pca(const RowMatrixXf& x,
                                const std::string& kind) const {
  const int components = static_cast<int>(3 * latents_.phase.cols());
  if (components > x.cols()) {
    throw InputError("clusters",
                     "clusters.features",
                     kind + " projects " + std::to_string(x.cols()) +
                         " dims on 3C = " + std::to_string(components) +
                         " components: too many latent channels");
  }
  const PcaModel pca = FitPca(x, fit_, components);
  VLOG(1) << "clusters: " << kind << " PCA " << x.cols() << " -> " << components
          << " dims, " << pca.iterations << " subspace steps";
  return ProjectPca(x, pca);
}

// The normalised 67-d window of each latent row, channel-major: column
// c * Tw + t is dimension c at frame t (stages/windows/windows.h).
const RowMatrixXf& FeatureBuilder::Raw() {
  if (raw_.size() > 0 || rows_.empty()) return raw_;
  std::vector<const RowMatrixXf*> features;
  for (const auto& m : store_.motions) features.push_back(&m.features);
  stages::WindowSet set;
  set.motion = latents_.motion;
  set.centre = latents_.centre;
  set.clamped.assign(latents_.motion.size(), 0);
  const std::vector<float> flat = stages::GatherWindows(
      features, store_.mean, store_.std, set, rows_, window_length_);
  const int64_t dims = int64_t{stages::kMotionFeatureDims} * window_length_;
  raw_ = Eigen::Map<const RowMatrixXf>(
      flat.data(), static_cast<Eigen::Index>(rows_.size()), dims);
  return raw_;
}

}  // namespace comand::clusters
