#pragma once
// The clusters stage's take-away label files (architecture.md §2.1), as
// text: clusters/labels.tsv (one row per clustered latent window),
// clusters/motions.tsv (per motion its cluster names over time) and
// clusters/table1.md (the paper's Table 1). The stage writes them with
// WriteFileAtomic; the formats are documented in clusters_stage.h.
//
// Times: latent window j of an N-frame motion is centred on frame
// min(20 j + 10, N - 1) (stages/windows/windows.h) and stands for the second
// [j, min(j + 1, N / 20)) s of the motion at 20 fps: start_s = j, end_s =
// min(j + 1, N / 20) (its 41-frame window itself reaches 1 s further on each
// side). Seconds print with no decimals when whole, else up to two
// ("3", "2.5", "3.45").

#include <cstdint>
#include <string>
#include <vector>

namespace comand::clusters {

// One clustered latent window.
struct WindowRow {
  int32_t motion = 0;    // index in the motion store
  std::string name;      // the motion's name
  int64_t frames = 0;    // N, the motion's frames (20 fps)
  int64_t window = 0;    // j: the window's index within its motion, 0-based
  int32_t cluster = 0;   // cluster id
  double distance = 0;   // to its centroid (clustered, z-scored space)
  bool outlier = false;  // clusters.outliers flagged it
};

// start_s = j and end_s = min(j + 1, frames / 20) of window j.
double WindowStart(int64_t window);
double WindowEnd(int64_t window, int64_t frames);

// "3", "2.5", "3.45": at most two decimals, none when whole.
std::string FormatSeconds(double seconds);

// labels.tsv: the header line
//   motion window start_s end_s cluster cluster_name distance outlier
// (tab-separated), then one line per row in the given (latent) order;
// distance with 4 decimals, outlier 0 or 1. names: [k] cluster names.
std::string LabelsTsv(const std::vector<WindowRow>& rows,
                      const std::vector<std::string>& names);

// The run-length merged cluster names of one motion's windows in time
// order: "walk 0–3 s, wave right hand 3–5 s" (an en dash between the
// times). `windows` are one motion's rows in window order.
std::string MergeSegments(const std::vector<WindowRow>& windows,
                          const std::vector<std::string>& names);

// motions.tsv: the header line `motion frames seconds segments`, then one
// line per motion in first-appearance order of `rows` (whose windows of one
// motion are consecutive); seconds = frames / 20.
std::string MotionsTsv(const std::vector<WindowRow>& rows,
                       const std::vector<std::string>& names);

// One row of Table 1.
struct Table1Row {
  int id = 0;
  std::string name;
  int64_t inliers = 0, outliers = 0;
  std::string label;    // the dominant label's name; "" without labels
  double share = 0;     // of the inliers carrying it, in [0, 1]
  bool mixed = false;   // share < 0.5
  std::string picture;  // relative path of the nearest sample's picture
};

// table1.md: a heading from `title`, then one table row per cluster (id,
// name, size = inliers, outliers, dominant label, share in %, mixed, the
// picture as a Markdown image), then the name-quality line: `name_quality`
// (NaN: "n/a") with `matched` of `with_verb` clusters.
std::string Table1Markdown(const std::string& title,
                           const std::vector<Table1Row>& rows,
                           double name_quality,
                           int64_t matched,
                           int64_t with_verb);

}  // namespace comand::clusters
