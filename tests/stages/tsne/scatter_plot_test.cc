#include "stages/tsne/scatter_plot.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "stages/tsne/tsne.h"
#include "tests/stages/tsne/png_test_util.h"

namespace comand::tsne {
namespace {

namespace fs = std::filesystem;

using testing::BigEndian32;
using testing::TestDir;

// Checks the PNG signature and that IHDR holds width x height.
void ExpectPng(const std::string& path, int width, int height) {
  const std::string bytes = ReadFile(path);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(bytes, 16), static_cast<uint32_t>(width));
  EXPECT_EQ(BigEndian32(bytes, 20), static_cast<uint32_t>(height));
}

// `groups` rings of points, with every 7th point unassigned.
RowMatrixXf Rings(int groups, int per_group, std::vector<int>* group) {
  RowMatrixXf xy(groups * per_group, 2);
  group->clear();
  for (int g = 0; g < groups; ++g) {
    const double cx = 10 * std::cos(2 * M_PI * g / groups);
    const double cy = 10 * std::sin(2 * M_PI * g / groups);
    for (int k = 0; k < per_group; ++k) {
      const int i = g * per_group + k;
      xy(i, 0) = static_cast<float>(cx + 0.6 * std::cos(k * 2.4));
      xy(i, 1) = static_cast<float>(cy + 0.6 * std::sin(k * 2.4) * (k % 5) / 4);
      group->push_back(i % 7 == 0 ? -1 : g);
    }
  }
  return xy;
}

TEST(WriteScatterPng, Nominal) {
  const std::string dir = TestDir("WriteScatterPng.Nominal");
  std::vector<int> group;
  const RowMatrixXf xy = Rings(6, 40, &group);
  const std::string path = dir + "/map.png";
  WriteScatterPng(path,
                  xy,
                  group,
                  {"walk", "run", "jump", "kick", "punch", "dance"},
                  "t-SNE of six groups",
                  640,
                  480);
  ExpectPng(path, 640, 480);
  EXPECT_EQ(RemoveTempFiles(dir), 0);  // renamed into place, no leftovers
}

TEST(WriteScatterPng, ManyGroupsCycleShapes) {
  const std::string dir = TestDir("WriteScatterPng.ManyGroupsCycleShapes");
  std::vector<int> group;
  const RowMatrixXf xy = Rings(70, 15, &group);
  std::vector<std::string> names;
  for (int g = 0; g < 60; ++g) names.push_back("cluster " + std::to_string(g));
  WriteScatterPng(dir + "/many.png", xy, group, names, "70 groups");
  ExpectPng(dir + "/many.png", 1000, 800);
}

TEST(WriteScatterPng, RejectsBadInput) {
  const std::string dir = TestDir("WriteScatterPng.RejectsBadInput");
  const std::string path = dir + "/bad.png";
  std::vector<int> group(5, 0);
  auto message = [&](const RowMatrixXf& xy,
                     const std::vector<int>& g,
                     int w) -> std::string {
    try {
      WriteScatterPng(path, xy, g, {}, "t", w, 400);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(RowMatrixXf::Zero(5, 3), group, 600),
            path + ": xy: expected shape [N, 2], got [5, 3]");
  EXPECT_EQ(message(RowMatrixXf::Zero(4, 2), group, 600),
            path + ": group: expected 4 entries (one per point), got 5");
  group[2] = -2;
  EXPECT_EQ(message(RowMatrixXf::Zero(5, 2), group, 600),
            path + ": group: expected >= -1, got -2 at point 2");
  group[2] = 0;
  EXPECT_EQ(message(RowMatrixXf::Zero(5, 2), group, 100),
            path + ": size: expected at least 200 x 150 pixels, got 100 x 400");
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(
      WriteScatterPng(
          dir + "/no/such/dir/x.png", RowMatrixXf::Zero(5, 2), group, {}, "t"),
      InputError);
}

// Renders a real t-SNE map for a look by eye: /tmp/tsne_test.png.
TEST(WriteScatterPng, RendersTsneOfBlobs) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 1);
  const int blobs = 8, per_blob = 50;
  RowMatrixXf x(blobs * per_blob, 10);
  std::vector<int> group;
  for (int i = 0; i < x.rows(); ++i) {
    for (int c = 0; c < 10; ++c) x(i, c) = noise(rng);
    x(i, (i / per_blob) % 10) += 12;
    group.push_back(i % 23 == 0 ? -1 : i / per_blob);
  }
  TsneOptions options;
  options.iterations = 500;
  const RowMatrixXf y = Tsne(x, options);
  WriteScatterPng("/tmp/tsne_test.png",
                  y,
                  group,
                  {"idle",
                   "walk",
                   "run",
                   "jump",
                   "kick",
                   "punch",
                   "a rather long cluster name that gets clipped",
                   "dance"},
                  "t-SNE of 8 Gaussian blobs (10-d)");
  ExpectPng("/tmp/tsne_test.png", 1000, 800);
}

}  // namespace
}  // namespace comand::tsne
