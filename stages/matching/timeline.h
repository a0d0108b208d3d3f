#pragma once
// clang-format off
// The timeline SPEC of `comand compose` (architecture.md §2, models.md §6):
// comma-separated items ACTION@START-END, times in seconds, where ACTION is
//   cluster:ID        a cluster id of the cluster table (0 <= ID < K)
//   NAME              a cluster name of the table ("kick", "walk-2",
//                     "wave right hand"), matched exactly after trimming
//   "free text"       double-quoted; \" is a quote and \\ a backslash inside,
//                     any other backslash is kept; commas are text
//   blank             blank latents (the word wins over a cluster so named)
// Rules:
// - One latent per second: START and END round half up to whole seconds
//   (0.5 -> 1, 2.49 -> 2), exactly on the decimal text.
// - The timeline is [0, J), J the largest rounded END; seconds no item covers
//   are blank. Items may come in any order.
// - Errors: an empty spec or item, a malformed item or time, a negative time,
//   END <= START, a rounded length of 0, a timeline past kMaxTimelineSeconds,
//   an unknown name (the error lists the names), a name several clusters
//   share (it lists their ids), a cluster id out of range, and overlapping
//   items. Overlap is judged on the times as written, [START, END) half-open
//   (touching is fine): the spec forbids overlapping items, and since
//   rounding half up is monotone, items that do not overlap as written never
//   share a second after rounding. So "a@0-1.4,b@1.3-2" is an error although
//   its rounded items [0, 1) and [1, 2) would not collide.
// Errors are InputError("<source> '<spec>'", "item N '<item text>'",
// problem), N counting items from 1; an error produces no timeline.
// clang-format on

#include <string>
#include <vector>

namespace comand::matching {

// The longest timeline accepted, in seconds (one hour, 72,000 frames).
constexpr int kMaxTimelineSeconds = 3600;

enum class SlotKind { kBlank, kCluster, kText };

// One run of seconds [start, end) with one action.
struct TimelineSegment {
  SlotKind kind = SlotKind::kBlank;
  int value = -1;  // cluster id (kCluster), index into Timeline::texts (kText)
  int start = 0;   // s, rounded
  int end = 0;     // s, rounded, > start
  int item = 0;    // position of its item in the spec (from 1); 0: a gap
};

// One second of the timeline.
struct TimelineSlot {
  SlotKind kind = SlotKind::kBlank;
  int value = -1;    // as TimelineSegment::value
  int segment = -1;  // index into Timeline::segments
};

struct Timeline {
  std::vector<TimelineSlot> slots;        // [J], slot t = second [t, t+1)
  std::vector<TimelineSegment> segments;  // in time order, covering [0, J);
                                          // blank items and gaps included
  std::vector<std::string> texts;         // free texts (unescaped), in time
                                          // order: texts[v] of kText value v
  int seconds() const { return static_cast<int>(slots.size()); }  // J
};

// Parses `spec` against the cluster names `cluster_names` [K] (name of
// cluster id c at c, as in clusters/report.json). `source` names the spec
// in errors (the flag, e.g. "--timeline"). Throws InputError (see above).
Timeline ParseTimeline(const std::string& spec,
                       const std::vector<std::string>& cluster_names,
                       const std::string& source = "--timeline");

// The cluster names of clusters/report.json: clusters[] with `id` 0..K-1 and
// `name`, returned indexed by id. Throws InputError naming the file and the
// record (clusters[3].name) when the table is malformed.
std::vector<std::string> ReadClusterNames(const std::string& report_json);

}  // namespace comand::matching
