#include "eval/multiaction.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "pipeline/core/error.h"

namespace comand::eval {

std::vector<ActionChoice> DominantActions(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& member_label,
    int k,
    double min_share,
    int min_size) {
  if (assignment.size() != member_label.size()) {
    throw InputError("eval",
                     "DominantActions",
                     "assignment and member_label differ in length");
  }
  std::vector<int> size(k, 0);
  std::vector<std::map<int, int>> counts(k);
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int c = assignment[i];
    if (c < 0 || c >= k) {
      throw InputError("eval",
                       "DominantActions",
                       "cluster id " + std::to_string(c) + " not in [0, " +
                           std::to_string(k) + ")");
    }
    ++size[c];
    if (member_label[i] >= 0) ++counts[c][member_label[i]];
  }
  // Per label, the cluster with the highest share (lower id on ties).
  std::map<int, ActionChoice> best;
  for (int c = 0; c < k; ++c) {
    if (size[c] < min_size) continue;
    for (const auto& [label, n] : counts[c]) {
      const double share = static_cast<double>(n) / size[c];
      if (share < min_share) continue;
      auto it = best.find(label);
      if (it == best.end() || share > it->second.share)
        best[label] = {c, label, share, size[c]};
    }
  }
  std::vector<ActionChoice> out;
  for (const auto& [label, choice] : best) out.push_back(choice);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.cluster < b.cluster;
  });
  return out;
}

std::vector<std::vector<int>> DrawCombinations(int num_actions,
                                               int per_sequence,
                                               int count,
                                               uint64_t seed) {
  if (per_sequence < 1 || per_sequence > num_actions) {
    throw InputError("eval",
                     "DrawCombinations",
                     std::to_string(per_sequence) + " distinct actions of " +
                         std::to_string(num_actions));
  }
  std::mt19937_64 rng(seed);
  std::vector<std::vector<int>> out;
  std::vector<int> pool(num_actions);
  for (int s = 0; s < count; ++s) {
    for (int i = 0; i < num_actions; ++i) pool[i] = i;
    for (int i = 0; i < per_sequence; ++i) {
      const int j = i + static_cast<int>(rng() % (num_actions - i));
      std::swap(pool[i], pool[j]);
    }
    out.emplace_back(pool.begin(), pool.begin() + per_sequence);
  }
  return out;
}

JerkSplit JerkAroundBoundaries(const RowMatrixXf& joints,
                               const std::vector<int>& boundaries,
                               double fps,
                               double half_frames) {
  if (joints.rows() < 4 || joints.cols() % 3 != 0) {
    throw InputError("eval",
                     "JerkAroundBoundaries",
                     "need [T >= 4, 3·joints] positions, got [" +
                         std::to_string(joints.rows()) + ", " +
                         std::to_string(joints.cols()) + "]");
  }
  const int64_t nj = joints.cols() / 3;
  const double scale = fps * fps * fps;
  double sum[2] = {0, 0};
  int64_t n[2] = {0, 0};
  for (int64_t t = 0; t + 3 < joints.rows(); ++t) {
    const double at = t + 1.5;
    bool near = false;
    for (int b : boundaries) near = near || std::abs(at - b) <= half_frames;
    for (int64_t j = 0; j < nj; ++j) {
      double sq = 0;
      for (int d = 0; d < 3; ++d) {
        const int64_t c = 3 * j + d;
        const double v = double(joints(t + 3, c)) - 3.0 * joints(t + 2, c) +
                         3.0 * joints(t + 1, c) - double(joints(t, c));
        sq += v * v;
      }
      sum[near] += std::sqrt(sq) * scale;
      ++n[near];
    }
  }
  JerkSplit s;
  s.within = n[0] ? sum[0] / n[0] : 0.0;
  s.transition = n[1] ? sum[1] / n[1] : 0.0;
  s.ratio = s.within > 0 ? s.transition / s.within : 0.0;
  return s;
}

FootSkate FootSkating(const RowMatrixXf& joints, double fps, double height) {
  if (joints.cols() != 66) {
    throw InputError("eval",
                     "FootSkating",
                     "need [T, 66] positions, got " +
                         std::to_string(joints.cols()) + " columns");
  }
  double sum = 0;
  int64_t contacts = 0, steps = 0;
  for (int joint : {7, 8, 10, 11}) {
    for (int64_t t = 0; t + 1 < joints.rows(); ++t) {
      ++steps;
      if (joints(t, 3 * joint + 1) >= height ||
          joints(t + 1, 3 * joint + 1) >= height)
        continue;
      const double dx = double(joints(t + 1, 3 * joint)) - joints(t, 3 * joint);
      const double dz =
          double(joints(t + 1, 3 * joint + 2)) - joints(t, 3 * joint + 2);
      sum += std::sqrt(dx * dx + dz * dz) * fps;
      ++contacts;
    }
  }
  FootSkate f;
  f.speed = contacts ? sum / contacts : 0.0;
  f.contact_share = steps ? static_cast<double>(contacts) / steps : 0.0;
  return f;
}

RowMatrixXf CrossFadeConcat(const std::vector<RowMatrixXf>& clips,
                            int segment_frames,
                            int fade_frames) {
  const int h = fade_frames / 2;
  if (clips.empty() || segment_frames < 1 || fade_frames < 0 ||
      fade_frames % 2 != 0 || fade_frames > segment_frames) {
    throw InputError("eval",
                     "CrossFadeConcat",
                     "need clips, S >= 1 and an even fade F <= S");
  }
  const int64_t cols = clips[0].cols();
  for (const RowMatrixXf& c : clips) {
    if (c.rows() != segment_frames + fade_frames || c.cols() != cols) {
      throw InputError("eval",
                       "CrossFadeConcat",
                       "every clip must be [S + F, D] = [" +
                           std::to_string(segment_frames + fade_frames) + ", " +
                           std::to_string(cols) + "]");
    }
  }
  const int n = static_cast<int>(clips.size());
  RowMatrixXf out(int64_t(n) * segment_frames, cols);
  for (int i = 0; i < n; ++i) {
    for (int u = 0; u < segment_frames; ++u) {
      const int64_t t = int64_t(i) * segment_frames + u;
      out.row(t) = clips[i].row(u + h);
    }
  }
  for (int i = 0; i + 1 < n; ++i) {
    const int64_t b = int64_t(i + 1) * segment_frames;
    for (int64_t t = b - h; t < b + h; ++t) {
      const float w = static_cast<float>((t - b + h + 0.5) / fade_frames);
      out.row(t) = (1.0f - w) * clips[i].row(t - i * segment_frames + h) +
                   w * clips[i + 1].row(t - b + h);
    }
  }
  return out;
}

}  // namespace comand::eval
