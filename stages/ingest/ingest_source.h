#pragma once
// The three inputs of the ingest stage behind one interface: a source lists
// its items (clips, files) and loads one item at a time into motion records.
// Load() is called from several threads at once and must only read shared
// state; a bad item throws InputError naming the file and the problem, and
// the stage skips and counts it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "stages/ingest/ingest_options.h"
#include "stages/ingest/motion_store.h"

namespace comand::stages {

// A loaded motion with its labels as names (indices are assigned once all
// items are in, so they do not depend on the loading order).
struct LoadedMotion {
  MotionRecord record;
  std::string content, style, verb;  // "" = none
  bool has_split = false;            // humanml3d: the split came with the data
};

struct LoadedItem {
  std::vector<LoadedMotion> motions;  // originals, then mirrored copies
  int64_t captions_generated = 0;     // template captions made from labels
  std::vector<std::string>
      notes;  // non-fatal problems (bad caption lines, ...)
  std::vector<std::string>
      dropped;  // parts dropped with the reason ("too_short", ...)
};

class IngestSource {
 public:
  virtual ~IngestSource() = default;
  virtual int64_t NumItems() const = 0;
  // The item's file (or id), for messages.
  virtual std::string ItemName(int64_t i) const = 0;
  virtual LoadedItem Load(int64_t i) const = 0;
  // Normalisation statistics that come with the data (HumanML3D's Mean.npy
  // and Std.npy); false when the stage must compute them.
  virtual bool StatsFromData(Eigen::VectorXf* mean,
                             Eigen::VectorXf* std) const {
    (void)mean;
    (void)std;
    return false;
  }
};

std::unique_ptr<IngestSource> MakeSyntheticSource(const IngestOptions& options,
                                                  uint64_t seed);
std::unique_ptr<IngestSource> MakeBvhSource(const IngestOptions& options);
std::unique_ptr<IngestSource> MakeHumanMl3dSource(const IngestOptions& options);

// Shared helpers of the sources.

// An item rejected for a reason the stage counts by category ("too_short",
// "too_long", "nan", ...); any other InputError counts as "bad_input".
class SkipError : public InputError {
 public:
  SkipError(std::string category,
            const std::string& source,
            const std::string& problem)
      : InputError(source, "", problem), category_(std::move(category)) {}
  const std::string& category() const { return category_; }

 private:
  std::string category_;
};

// Raw world joints [T, 66] (metres, Y up, 20 fps) -> a record with the
// HumanML3D features [T-1, 263] and joints recovered from them [T-1, 66].
MotionRecord MakeRecord(const std::string& name,
                        const std::string& source,
                        const RowMatrixXd& raw_joints,
                        double foot_threshold);

// The mirrored copy of `original` (built from its raw joints, quirk Q7),
// with captions and labels mirrored by text::MirrorText
// ("kick_left" -> "kick_right").
LoadedMotion MirrorMotion(const LoadedMotion& original,
                          const RowMatrixXd& raw_joints,
                          double foot_threshold);

// Cuts [T, 66] raw joints into segments whose feature rows lie in
// [min_frames, max_frames]: consecutive pieces of max_frames + 1 frames,
// the rest kept when long enough. One piece when T - 1 <= max_frames.
std::vector<RowMatrixXd> SegmentRawJoints(const RowMatrixXd& raw,
                                          int min_frames,
                                          int max_frames);

}  // namespace comand::stages
