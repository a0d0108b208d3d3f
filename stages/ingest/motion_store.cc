#include "stages/ingest/motion_store.h"

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"

namespace comand::stages {

const char* SplitName(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  return "?";
}

std::vector<int> MotionStore::IndicesOf(Split split) const {
  std::vector<int> out;
  for (size_t i = 0; i < motions.size(); ++i) {
    if (motions[i].split == split) out.push_back(static_cast<int>(i));
  }
  return out;
}

void WriteMotionStore(const std::string& path, const MotionStore& store) {
  const int64_t m = static_cast<int64_t>(store.motions.size());
  std::vector<std::string> names, sources, cap_text, cap_tokens;
  std::vector<int32_t> split, mirror_of, content, style, verb, cap_motion;
  std::vector<uint8_t> mirrored;
  std::vector<float> step_frequency, cap_start, cap_end;
  std::vector<int64_t> offset = {0};
  for (const MotionRecord& r : store.motions) {
    CHECK_EQ(r.joints.rows(), r.features.rows()) << r.name;
    CHECK_EQ(r.joints.cols(), 66);
    CHECK_EQ(r.features.cols(), 263);
    names.push_back(r.name);
    sources.push_back(r.source);
    split.push_back(static_cast<int32_t>(r.split));
    mirrored.push_back(r.mirrored ? 1 : 0);
    mirror_of.push_back(r.mirror_of);
    content.push_back(r.content);
    style.push_back(r.style);
    verb.push_back(r.verb);
    step_frequency.push_back(r.step_frequency);
    offset.push_back(offset.back() + r.joints.rows());
    for (const StoredCaption& c : r.captions) {
      cap_motion.push_back(static_cast<int32_t>(names.size() - 1));
      cap_text.push_back(c.text);
      cap_tokens.push_back(c.tokens);
      cap_start.push_back(c.start);
      cap_end.push_back(c.end);
    }
  }
  const int64_t frames = offset.back();
  RowMatrixXf joints(frames, 66), features(frames, 263);
  for (int64_t i = 0; i < m; ++i) {
    const MotionRecord& r = store.motions[i];
    joints.middleRows(offset[i], r.joints.rows()) = r.joints;
    features.middleRows(offset[i], r.features.rows()) = r.features;
  }
  Hdf5Writer w(path);
  w.WriteStrings("/motions/name", names);
  w.WriteStrings("/motions/source", sources);
  w.WriteVector("/motions/split", split);
  w.WriteU8("/motions/mirrored", {m}, mirrored.data());
  w.WriteVector("/motions/mirror_of", mirror_of);
  w.WriteVector("/motions/content", content);
  w.WriteVector("/motions/style", style);
  w.WriteVector("/motions/verb", verb);
  w.WriteVector("/motions/step_frequency", step_frequency);
  w.WriteVector("/motions/frame_offset", offset);
  w.WriteMatrix("/joints", joints);
  w.WriteMatrix("/features", features);
  w.WriteVector("/captions/motion", cap_motion);
  w.WriteStrings("/captions/text", cap_text);
  w.WriteStrings("/captions/tokens", cap_tokens);
  w.WriteVector("/captions/start", cap_start);
  w.WriteVector("/captions/end", cap_end);
  w.WriteStrings("/labels/content", store.content_names);
  w.WriteStrings("/labels/style", store.style_names);
  w.WriteStrings("/labels/verb", store.verb_names);
  CHECK_EQ(store.mean.size(), 263);
  CHECK_EQ(store.std.size(), 263);
  w.WriteF32("/stats/mean", {263}, store.mean.data());
  w.WriteF32("/stats/std", {263}, store.std.data());
  w.SetAttribute("/", "source", store.source);
  w.SetAttribute("/", "config", store.config);
  w.Commit();
}

namespace {

template <typename T>
void CheckCount(const Hdf5Reader& r,
                const std::string& name,
                const std::vector<T>& v,
                size_t n) {
  if (v.size() != n) {
    throw InputError(r.path(),
                     name,
                     "expected " + std::to_string(n) + " entries, got " +
                         std::to_string(v.size()));
  }
}

}  // namespace

MotionStore ReadMotionStore(const std::string& path) {
  Hdf5Reader r(path);
  MotionStore s;
  s.source = r.ReadAttribute("/", "source");
  s.config =
      r.HasAttribute("/", "config") ? r.ReadAttribute("/", "config") : "";
  const std::vector<std::string> names = r.ReadStrings("/motions/name");
  const size_t m = names.size();
  const auto sources = r.ReadStrings("/motions/source");
  const auto split = r.ReadI32("/motions/split", {int64_t(m)});
  const auto mirrored = r.ReadU8("/motions/mirrored", {int64_t(m)});
  const auto mirror_of = r.ReadI32("/motions/mirror_of", {int64_t(m)});
  const auto content = r.ReadI32("/motions/content", {int64_t(m)});
  const auto style = r.ReadI32("/motions/style", {int64_t(m)});
  const auto verb = r.ReadI32("/motions/verb", {int64_t(m)});
  const auto step = r.ReadF32("/motions/step_frequency", {int64_t(m)});
  const auto offset = r.ReadI64("/motions/frame_offset", {int64_t(m + 1)});
  CheckCount(r, "/motions/source", sources, m);
  const RowMatrixXf joints = r.ReadMatrixF32("/joints", 66);
  const RowMatrixXf features = r.ReadMatrixF32("/features", 263);
  if (joints.rows() != features.rows() || joints.rows() != offset.back()) {
    throw InputError(path,
                     "/joints",
                     "frame counts of /joints, /features and "
                     "/motions/frame_offset disagree");
  }
  s.motions.resize(m);
  for (size_t i = 0; i < m; ++i) {
    MotionRecord& rec = s.motions[i];
    rec.name = names[i];
    rec.source = sources[i];
    if (split[i] < 0 || split[i] > 2)
      throw InputError(
          path, "/motions/split", "bad split " + std::to_string(split[i]));
    rec.split = static_cast<Split>(split[i]);
    rec.mirrored = mirrored[i] != 0;
    rec.mirror_of = mirror_of[i];
    rec.content = content[i];
    rec.style = style[i];
    rec.verb = verb[i];
    rec.step_frequency = step[i];
    if (offset[i + 1] < offset[i])
      throw InputError(path, "/motions/frame_offset", "not increasing");
    rec.joints = joints.middleRows(offset[i], offset[i + 1] - offset[i]);
    rec.features = features.middleRows(offset[i], offset[i + 1] - offset[i]);
  }
  const auto cap_motion = r.ReadI32("/captions/motion");
  const auto cap_text = r.ReadStrings("/captions/text");
  const auto cap_tokens = r.ReadStrings("/captions/tokens");
  const auto cap_start = r.ReadF32("/captions/start");
  const auto cap_end = r.ReadF32("/captions/end");
  CheckCount(r, "/captions/text", cap_text, cap_motion.size());
  CheckCount(r, "/captions/tokens", cap_tokens, cap_motion.size());
  CheckCount(r, "/captions/start", cap_start, cap_motion.size());
  CheckCount(r, "/captions/end", cap_end, cap_motion.size());
  for (size_t c = 0; c < cap_motion.size(); ++c) {
    if (cap_motion[c] < 0 || static_cast<size_t>(cap_motion[c]) >= m) {
      throw InputError(path,
                       "/captions/motion",
                       "index out of range at caption " + std::to_string(c));
    }
    s.motions[cap_motion[c]].captions.push_back(
        {cap_text[c], cap_tokens[c], cap_start[c], cap_end[c]});
  }
  s.content_names = r.ReadStrings("/labels/content");
  s.style_names = r.ReadStrings("/labels/style");
  s.verb_names = r.ReadStrings("/labels/verb");
  const auto mean = r.ReadF32("/stats/mean", {263});
  const auto std = r.ReadF32("/stats/std", {263});
  s.mean = Eigen::Map<const Eigen::VectorXf>(mean.data(), 263);
  s.std = Eigen::Map<const Eigen::VectorXf>(std.data(), 263);
  return s;
}

}  // namespace comand::stages
