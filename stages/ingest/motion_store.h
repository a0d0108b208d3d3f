#pragma once
// clang-format off
// The motion store: the ingest stage's output and every later stage's
// source of motions (architecture.md §1). One HDF5 file, `ingest/motions.h5`:
//
//   /motions/name           [M] str  motion id ("012314", "M012314",
//                                    "dataset-1_walk_normal_001@1",
//                                    "walk-0007")
//   /motions/source         [M] str  file it came from (or
//                                    "synthetic:<action>:<seed>")
//   /motions/split          [M] i32  0 train, 1 val, 2 test
//   /motions/mirrored       [M] u8   1 for a mirrored copy
//   /motions/mirror_of      [M] i32  index of the original of a mirrored
//                                    copy, else -1
//   /motions/content        [M] i32  content/action label index into
//                                    /labels/content, or -1
//   /motions/style          [M] i32  style label index into /labels/style,
//                                    or -1
//   /motions/verb           [M] i32  coarse verb index into /labels/verb,
//                                    or -1
//   /motions/step_frequency [M] f32  generator's step frequency (Hz) for
//                                    synthetic locomotion, NaN otherwise
//   /motions/frame_offset   [M+1] i64 motion m owns rows
//                                    [offset[m], offset[m+1])
//   /joints                 [F, 66] f32 per frame the 22 joint positions
//                                    (m, Y up): recover_from_ric of the
//                                    features, canonical (frame 0 faces +Z
//                                    at the origin), exactly as HumanML3D's
//                                    new_joints; row r = frame r
//   /features               [F, 263] f32 HumanML3D features, same frames
//   /captions/motion        [C] i32  motion index of each caption
//   /captions/text          [C] str  caption
//   /captions/tokens        [C] str  "word/POS word/POS ..." (HumanML3D
//                                    format)
//   /captions/start, /end   [C] f32  seconds within the motion (0, 0 =
//                                    whole)
//   /labels/content, /labels/style, /labels/verb  [L] str  label names
//   /stats/mean, /stats/std [263] f32 normalisation statistics (models.md
//                                    §0)
//   attributes on "/": source (synthetic|bvh|humanml3d), config (merged YAML)
//
// A motion's joints and features have the same number of rows T' (the
// features of T input frames are T-1 rows; joints are recovered from them).
// clang-format on

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::stages {

enum class Split : int32_t { kTrain = 0, kVal = 1, kTest = 2 };
const char* SplitName(Split split);

struct StoredCaption {
  std::string text;
  std::string tokens;        // "word/POS ..." space separated
  float start = 0, end = 0;  // seconds; 0, 0 = the whole motion
};

struct MotionRecord {
  std::string name;
  std::string source;
  Split split = Split::kTrain;
  bool mirrored = false;
  int32_t mirror_of = -1;
  int32_t content = -1, style = -1, verb = -1;
  float step_frequency = std::numeric_limits<float>::quiet_NaN();
  RowMatrixXf joints;    // [T', 66] f32
  RowMatrixXf features;  // [T', 263] f32
  std::vector<StoredCaption> captions;
};

struct MotionStore {
  std::string source;  // synthetic | bvh | humanml3d
  std::string config;  // merged config YAML
  std::vector<std::string> content_names, style_names, verb_names;
  std::vector<MotionRecord> motions;
  Eigen::VectorXf mean, std;  // [263]

  // Indices of the motions of one split, in store order.
  std::vector<int> IndicesOf(Split split) const;
};

// Writes `store` to `path` atomically (Hdf5Writer).
void WriteMotionStore(const std::string& path, const MotionStore& store);
// Reads the whole store; throws InputError naming the file and dataset on
// any missing or misshapen dataset.
MotionStore ReadMotionStore(const std::string& path);

}  // namespace comand::stages
