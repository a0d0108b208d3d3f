#include "stages/clusters/cluster_outputs.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

namespace comand::clusters {
namespace {

const std::string kDash = "\xe2\x80\x93";  // en dash

// Windows of one motion of `frames` frames with the given clusters.
std::vector<WindowRow> Motion(int32_t motion,
                              const std::string& name,
                              int64_t frames,
                              const std::vector<int32_t>& clusters) {
  std::vector<WindowRow> rows;
  for (size_t j = 0; j < clusters.size(); ++j) {
    rows.push_back({motion,
                    name,
                    frames,
                    static_cast<int64_t>(j),
                    clusters[j],
                    0.5 + static_cast<double>(j),
                    j == 1});
  }
  return rows;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

TEST(FormatSeconds, DecimalsOnlyWhenNeeded) {
  EXPECT_EQ(FormatSeconds(0), "0");
  EXPECT_EQ(FormatSeconds(3), "3");
  EXPECT_EQ(FormatSeconds(2.5), "2.5");
  EXPECT_EQ(FormatSeconds(3.45), "3.45");
  EXPECT_EQ(FormatSeconds(95 / 20.0), "4.75");
}

TEST(WindowTimes, OneSecondPerLatentClampedToTheMotion) {
  EXPECT_EQ(WindowStart(2), 2.0);
  EXPECT_EQ(WindowEnd(2, 100), 3.0);
  EXPECT_EQ(WindowEnd(4, 95), 4.75);  // the last latent of a 4.75 s motion
  EXPECT_EQ(WindowEnd(0, 10), 0.5);   // a motion shorter than a second
}

TEST(MergeSegments, RunLengthMergesNamesOverTime) {
  const std::vector<std::string> names = {"walk", "wave right hand", "kick"};
  EXPECT_EQ(MergeSegments(Motion(0, "m", 100, {0, 0, 0, 1, 1}), names),
            "walk 0" + kDash + "3 s, wave right hand 3" + kDash + "5 s");
  EXPECT_EQ(MergeSegments(Motion(0, "m", 95, {0, 1, 0, 0, 2}), names),
            "walk 0" + kDash + "1 s, wave right hand 1" + kDash +
                "2 s, walk 2" + kDash + "4 s, kick 4" + kDash + "4.75 s");
  EXPECT_EQ(MergeSegments(Motion(0, "m", 50, {2, 2, 2}), names),
            "kick 0" + kDash + "2.5 s");
}

TEST(LabelsTsv, HeaderThenOneRowPerWindow) {
  std::vector<WindowRow> rows = Motion(0, "walk-0000", 95, {0, 0, 1});
  const std::vector<WindowRow> more = Motion(3, "run-0003", 30, {1});
  rows.insert(rows.end(), more.begin(), more.end());
  const std::vector<std::string> lines =
      Lines(LabelsTsv(rows, {"walk", "run fast"}));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0],
            "motion\twindow\tstart_s\tend_s\tcluster\tcluster_name\tdistance\t"
            "outlier");
  EXPECT_EQ(lines[1], "walk-0000\t0\t0\t1\t0\twalk\t0.5000\t0");
  EXPECT_EQ(lines[2], "walk-0000\t1\t1\t2\t0\twalk\t1.5000\t1");
  EXPECT_EQ(lines[3], "walk-0000\t2\t2\t3\t1\trun fast\t2.5000\t0");
  EXPECT_EQ(lines[4], "run-0003\t0\t0\t1\t1\trun fast\t0.5000\t0");
}

TEST(MotionsTsv, OneRowPerMotionInOrder) {
  std::vector<WindowRow> rows = Motion(5, "b", 50, {1, 1, 0});
  const std::vector<WindowRow> more = Motion(2, "a", 40, {0, 0});
  rows.insert(rows.end(), more.begin(), more.end());
  const std::vector<std::string> lines = Lines(MotionsTsv(rows, {"x", "y"}));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "motion\tframes\tseconds\tsegments");
  EXPECT_EQ(lines[1], "b\t50\t2.5\ty 0" + kDash + "2 s, x 2" + kDash + "2.5 s");
  EXPECT_EQ(lines[2], "a\t40\t2\tx 0" + kDash + "2 s");
}

TEST(Table1Markdown, OneRowPerClusterAndTheNameQuality) {
  const std::vector<Table1Row> rows = {
      {0, "walk", 40, 2, "walk", 0.9, false, "pictures/cluster_00.png"},
      {1, "wave hand", 10, 0, "bow", 0.3, true, "pictures/cluster_01.png"},
      {2, "empty", 0, 0, "", 0, false, ""}};
  const std::string md = Table1Markdown("Table 1", rows, 0.5, 1, 2);
  const std::vector<std::string> lines = Lines(md);
  int table_rows = 0;
  for (const std::string& l : lines)
    table_rows += l.rfind("| ", 0) == 0 && l.rfind("| id |", 0) != 0 &&
                          l.rfind("| ---", 0) != 0
                      ? 1
                      : 0;
  EXPECT_EQ(table_rows, 3);
  EXPECT_NE(md.find("| 0 | walk | 40 | 2 | walk | 90% |  | "
                    "![cluster 0](pictures/cluster_00.png) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 | wave hand | 10 | 0 | bow | 30% | mixed |"),
            std::string::npos);
  EXPECT_NE(md.find("| 2 | empty | 0 | 0 | — | — |  |  |"), std::string::npos);
  EXPECT_NE(md.find("**name quality**: 0.500 (1 of 2 clusters"),
            std::string::npos);
  EXPECT_NE(Table1Markdown("T", rows, NAN, 0, 0).find("n/a"),
            std::string::npos);
}

}  // namespace
}  // namespace comand::clusters
