// Fuzzes the timeline SPEC of `comand compose` (stages/matching/timeline.h).
// The first line of the input is the spec; each further line is the name of
// one cluster (id = line number - 1). An accepted timeline must be
// consistent: segments in order covering [0, J), slots pointing at them.

#include <sstream>
#include <vector>

#include <glog/logging.h>

#include "stages/matching/timeline.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {
namespace {

void CheckConsistent(const matching::Timeline& timeline, int num_clusters) {
  int t = 0;
  for (size_t s = 0; s < timeline.segments.size(); ++s) {
    const matching::TimelineSegment& segment = timeline.segments[s];
    CHECK_EQ(segment.start, t) << "segment " << s << " leaves a gap";
    CHECK_GT(segment.end, segment.start) << "segment " << s;
    if (segment.kind == matching::SlotKind::kCluster) {
      CHECK(segment.value >= 0 && segment.value < num_clusters);
    } else if (segment.kind == matching::SlotKind::kText) {
      CHECK(segment.value >= 0 &&
            segment.value < static_cast<int>(timeline.texts.size()));
    }
    for (; t < segment.end; ++t) {
      const matching::TimelineSlot& slot = timeline.slots.at(t);
      CHECK_EQ(slot.segment, static_cast<int>(s)) << "slot " << t;
      CHECK(slot.kind == segment.kind && slot.value == segment.value);
    }
  }
  CHECK_EQ(t, timeline.seconds()) << "segments do not cover the timeline";
  CHECK_LE(t, matching::kMaxTimelineSeconds);
}

}  // namespace

Outcome FuzzTimeline(const std::string& input) {
  std::istringstream lines(input);
  std::string spec, name;
  std::getline(lines, spec);
  std::vector<std::string> names;
  while (std::getline(lines, name)) names.push_back(name);
  return Guard([&] {
    CheckConsistent(matching::ParseTimeline(spec, names),
                    static_cast<int>(names.size()));
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzTimeline)
