#include "stages/ingest/ingest_source.h"

#include "pipeline/core/error.h"
#include "pipeline/core/motion/features.h"
#include "pipeline/core/motion/mirror.h"
#include "pipeline/core/motion/recover.h"
#include "pipeline/core/text/captions.h"

namespace comand::stages {

MotionRecord MakeRecord(const std::string& name,
                        const std::string& source,
                        const RowMatrixXd& raw_joints,
                        double foot_threshold) {
  motion::FeatureOptions options;
  options.foot_threshold = foot_threshold;
  options.source = source;
  MotionRecord r;
  r.name = name;
  r.source = source;
  r.features = motion::ExtractFeatures(raw_joints, options);
  if (!r.features.allFinite())
    throw InputError(
        source, "features", "non-finite HumanML3D features (degenerate pose)");
  r.joints = motion::RecoverFromRic(r.features, source);
  return r;
}

LoadedMotion MirrorMotion(const LoadedMotion& original,
                          const RowMatrixXd& raw_joints,
                          double foot_threshold) {
  const MotionRecord& o = original.record;
  LoadedMotion m;
  m.record = MakeRecord("M" + o.name,
                        o.source,
                        motion::MirrorJoints(raw_joints, o.source),
                        foot_threshold);
  m.record.source = o.source + " (mirrored)";
  m.record.mirrored = true;
  m.record.split = o.split;
  m.record.step_frequency = o.step_frequency;
  for (const StoredCaption& c : o.captions) {
    m.record.captions.push_back(
        {text::MirrorText(c.text), text::MirrorText(c.tokens), c.start, c.end});
  }
  m.content = text::MirrorText(original.content);
  m.style = original.style;
  m.verb = original.verb;
  m.has_split = original.has_split;
  return m;
}

std::vector<RowMatrixXd> SegmentRawJoints(const RowMatrixXd& raw,
                                          int min_frames,
                                          int max_frames) {
  std::vector<RowMatrixXd> out;
  const int64_t t = raw.rows();
  if (t - 1 <= max_frames) {
    out.push_back(raw);
    return out;
  }
  const int64_t piece = max_frames + 1;
  for (int64_t start = 0; start + min_frames + 1 <= t; start += piece) {
    const int64_t len = std::min<int64_t>(piece, t - start);
    if (len - 1 < min_frames) break;
    out.push_back(raw.middleRows(start, len));
  }
  return out;
}

}  // namespace comand::stages
