#pragma once
// Internal helpers of the synthetic generator: a portable random source and
// the smooth 1-D curves the action builders are made of. Header-only.
//
// Random draws never go through <random>'s distributions, whose algorithms
// are implementation-defined: every value comes from std::mt19937_64's raw
// 64-bit output, so the same seed gives the same bits with any standard
// library.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/frame_rate.h"

namespace comand::synth {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 1.0 / kFps;    // s per frame
constexpr double kGravity = 9.81;     // m/s², for jump flight arcs
constexpr double kDeg = kPi / 180.0;  // rad per degree

// Uniform draws from one motion's generator (seeded with seed + index).
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Uniform integer in [lo, hi] (inclusive); hi ≥ lo.
  int Int(int lo, int hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(engine_() % span);
  }
  // True with probability p.
  bool Chance(double p) { return Unit() < p; }
  // +1 or −1 with equal probability.
  double Sign() { return Chance(0.5) ? 1.0 : -1.0; }

 private:
  std::mt19937_64 engine_;
};

inline double Clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }
inline double Lerp(double a, double b, double s) { return a + (b - a) * s; }
// Cubic smoothstep of x clamped to [0, 1]: zero slope at both ends.
inline double Smooth(double x) {
  x = Clamp01(x);
  return x * x * (3.0 - 2.0 * x);
}
// Quintic smootherstep: zero slope and curvature at both ends.
inline double Smoother(double x) {
  x = Clamp01(x);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}
// 0 before t0, 1 after t1, smootherstep in between (t1 > t0).
inline double Ramp(double t, double t0, double t1) {
  return Smoother((t - t0) / (t1 - t0));
}
// 0 outside [t0, t1], rising to 1 in the middle: sin²(π s).
inline double Bump(double t, double t0, double t1) {
  if (t <= t0 || t >= t1) return 0.0;
  const double s = std::sin(kPi * (t - t0) / (t1 - t0));
  return s * s;
}
// Fractional part in [0, 1).
inline double Frac(double x) { return x - std::floor(x); }

// Cubic Hermite segment from (y0, v0) at t = 0 to (y1, v1) at t = duration;
// velocities in units per second.
inline double Hermite(
    double y0, double v0, double y1, double v1, double duration, double t) {
  const double s = std::min(1.0, std::max(0.0, t / duration));
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * duration * v0 +
         (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * duration * v1;
}

// A piecewise curve through (time, value) keys, constant outside; it never
// overshoots the keys. Eased (default): smootherstep between consecutive
// keys, so the value rests at every key. Flowing: a monotone cubic
// (Fritsch–Butland tangents) that keeps moving through intermediate keys
// going the same way, which lowers the peak rate of multi-key moves.
class KeyTrack {
 public:
  KeyTrack() = default;
  explicit KeyTrack(double value, bool flowing = false) : flowing_(flowing) {
    keys_.emplace_back(0.0, value);
  }
  // Appends a key; times must not decrease.
  KeyTrack& Add(double time, double value) {
    CHECK(keys_.empty() || time >= keys_.back().first);
    keys_.emplace_back(time, value);
    return *this;
  }
  // Appends a key `delay` seconds after the last one.
  KeyTrack& Then(double delay, double value) {
    return Add((keys_.empty() ? 0.0 : keys_.back().first) + delay, value);
  }
  double LastTime() const { return keys_.empty() ? 0.0 : keys_.back().first; }
  double LastValue() const { return keys_.empty() ? 0.0 : keys_.back().second; }
  double operator()(double t) const {
    CHECK(!keys_.empty());
    if (t <= keys_.front().first) return keys_.front().second;
    for (size_t i = 1; i < keys_.size(); ++i) {
      if (t < keys_[i].first) {
        const auto& [t0, v0] = keys_[i - 1];
        const auto& [t1, v1] = keys_[i];
        const double h = t1 - t0;
        if (h <= 0.0) return v1;
        if (!flowing_) return Lerp(v0, v1, Smoother((t - t0) / h));
        return Hermite(v0, Tangent(i - 1), v1, Tangent(i), h, t - t0);
      }
    }
    return keys_.back().second;
  }

 private:
  // Tangent at key i: zero at the ends and at turning points, else the
  // weighted harmonic mean of the neighbouring slopes (monotone, C1).
  double Tangent(size_t i) const {
    if (i == 0 || i + 1 >= keys_.size()) return 0.0;
    const double h0 = keys_[i].first - keys_[i - 1].first;
    const double h1 = keys_[i + 1].first - keys_[i].first;
    if (h0 <= 0.0 || h1 <= 0.0) return 0.0;
    const double d0 = (keys_[i].second - keys_[i - 1].second) / h0;
    const double d1 = (keys_[i + 1].second - keys_[i].second) / h1;
    if (d0 * d1 <= 0.0) return 0.0;
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
  }

  std::vector<std::pair<double, double>> keys_;
  bool flowing_ = false;
};

}  // namespace comand::synth
