// The Bandai Namco clips in ../shared/data/bandai against the reference
// values of its SKELETON.md §3.3 and §8, and its manifest.
#include <array>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/mocap/fk.h"
#include "pipeline/core/mocap/mapping.h"
#include "pipeline/core/mocap/resample.h"
#include "tests/testing/test_util.h"

namespace comand::mocap {
namespace {

struct ManifestRow {
  std::string path;
  int frames = 0;
  std::string sha256_bvh;
};

std::vector<ManifestRow> ReadManifest() {
  std::istringstream in(
      ReadFile(testing::SharedPath("data/bandai/manifest.tsv")));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::map<std::string, int> column;
  {
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, '\t'))
      column[field] = static_cast<int>(column.size());
  }
  std::vector<ManifestRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::istringstream split(line);
    std::string field;
    while (std::getline(split, field, '\t')) fields.push_back(field);
    ManifestRow row;
    row.path = fields.at(column.at("path"));
    row.frames = std::stoi(fields.at(column.at("frames")));
    row.sha256_bvh = fields.at(column.at("sha256_bvh"));
    rows.push_back(row);
  }
  return rows;
}

std::string ClipPath(const std::string& name) {
  return testing::SharedPath("data/bandai/dataset-1/data/" + name + ".bvh.gz");
}

// SKELETON.md §8: dataset-1_walk_normal_001, metres, 30 fps frame index.
constexpr std::array<std::array<double, 6>, motion::kNumJoints> kWalkReference =
    {{
        {-0.0171, 0.9027, -4.0712, -0.0228, 0.9137, 0.0911},
        {0.0460, 0.8769, -4.0735, 0.0414, 0.8905, 0.0896},
        {-0.0830, 0.8848, -4.0698, -0.0879, 0.8931, 0.0936},
        {-0.0074, 1.0597, -4.0681, -0.0198, 1.0710, 0.0877},
        {0.0391, 0.5159, -3.9239, 0.0259, 0.5552, 0.2897},
        {-0.0367, 0.5050, -3.9900, -0.0473, 0.5078, 0.1447},
        {-0.0053, 1.1046, -4.0677, -0.0189, 1.1159, 0.0865},
        {0.0431, 0.2516, -4.2370, 0.0344, 0.2014, 0.0831},
        {0.0048, 0.1174, -4.1165, 0.0077, 0.1174, 0.0326},
        {-0.0033, 1.1496, -4.0672, -0.0181, 1.1609, 0.0853},
        {0.0613, 0.1363, -4.2509, 0.0629, 0.0925, 0.1169},
        {-0.0133, 0.0425, -4.0277, -0.0124, 0.0425, 0.1209},
        {-0.0008, 1.3133, -4.0686, -0.0150, 1.3245, 0.0789},
        {0.0480, 1.2787, -4.0759, 0.0337, 1.2895, 0.0727},
        {-0.0511, 1.2803, -4.0656, -0.0654, 1.2918, 0.0829},
        {0.0012, 1.3773, -4.0768, -0.0133, 1.3883, 0.0690},
        {0.1013, 1.2763, -4.0796, 0.0871, 1.2873, 0.0712},
        {-0.1035, 1.2771, -4.0555, -0.1176, 1.2898, 0.0944},
        {0.1458, 1.0445, -4.1386, 0.1302, 1.0479, 0.0723},
        {-0.1795, 1.0463, -4.0691, -0.1904, 1.0577, 0.0952},
        {0.2141, 0.8324, -4.1439, 0.1821, 0.8360, 0.1178},
        {-0.2503, 0.8442, -4.0073, -0.2600, 0.8541, 0.1533},
    }};

// [frames, 66] metres at the file's 30 fps.
RowMatrixXd JointsAtSourceRate(const BvhClip& clip) {
  const ResolvedMapping mapping =
      ResolveMapping(BuiltinMapping("bandai", "", ""), clip, "clip");
  return ApplyMapping(mapping, ComputeWorldPositions(clip), 0.01);
}

TEST(Bandai, ReferenceJointPositions) {
  const BvhClip clip = ReadBvh(ClipPath("dataset-1_walk_normal_001"));
  ASSERT_EQ(clip.NumFrames(), 195);
  ASSERT_EQ(clip.joints.size(), 22u);
  ASSERT_EQ(clip.NumChannels(), 132);
  const RowMatrixXd joints = JointsAtSourceRate(clip);
  for (int j = 0; j < motion::kNumJoints; ++j) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(joints(0, 3 * j + k), kWalkReference[j][k], 1e-4)
          << motion::kJointNames[j] << " frame 0 axis " << k;
      EXPECT_NEAR(joints(100, 3 * j + k), kWalkReference[j][3 + k], 1e-4)
          << motion::kJointNames[j] << " frame 100 axis " << k;
    }
  }
}

TEST(Bandai, FkStartsAtJointRoot) {
  const BvhClip clip = ReadBvh(ClipPath("dataset-1_walk_normal_002"));
  const int hips = clip.FindJoint("Hips");
  ASSERT_EQ(hips, 1);
  const RowMatrixXd world = ComputeWorldPositions(clip);
  EXPECT_NEAR(world(15, 3 * hips + 0), -1.5504, 1e-4);
  EXPECT_NEAR(world(15, 3 * hips + 1), 92.2387, 1e-4);
  EXPECT_NEAR(world(15, 3 * hips + 2), 79.1346, 1e-4);
}

TEST(Bandai, LoadResamplesToTwentyFps) {
  const std::string path = ClipPath("dataset-1_walk_normal_001");
  const RowMatrixXd source = JointsAtSourceRate(ReadBvh(path));
  const RowMatrixXd joints = LoadBvhAsHumanMl3dJoints(path, BvhImportOptions());
  ASSERT_EQ(joints.rows(), 130);  // floor(194 · 2/3) + 1
  ASSERT_EQ(joints.cols(), 66);
  EXPECT_EQ(joints.row(0), source.row(0));
  EXPECT_EQ(joints.row(66), source.row(99));  // k = 66: s = 99
  EXPECT_TRUE(joints.row(67).isApprox(0.5 * (source.row(100) + source.row(101)),
                                      1e-15));
  EXPECT_EQ(joints.row(128), source.row(192));
  EXPECT_TRUE(joints.row(129).isApprox(
      0.5 * (source.row(193) + source.row(194)), 1e-15));
}

TEST(Bandai, ManifestHashIsOfTheDecompressedBytes) {
  const std::vector<ManifestRow> manifest = ReadManifest();
  ASSERT_EQ(manifest.size(), 524u);
  const std::string path =
      testing::SharedPath("data/bandai/" + manifest[0].path);
  EXPECT_EQ(Sha256Hex(ReadFile(path)), manifest[0].sha256_bvh);
}

TEST(Bandai, AllClipsLoad) {
  const BvhImportOptions options;
  const JointMapping mapping = MappingFromOptions(options, "options");
  int64_t total_frames = 0;
  for (const ManifestRow& row : ReadManifest()) {
    const std::string path = testing::SharedPath("data/bandai/" + row.path);
    const BvhClip clip = ReadBvh(path);
    EXPECT_EQ(clip.NumFrames(), row.frames) << row.path;
    EXPECT_EQ(FpsFromFrameTime(clip.frame_time), 30.0) << row.path;
    const RowMatrixXd joints =
        BvhClipToHumanMl3dJoints(clip, mapping, options, path);
    EXPECT_EQ(joints.rows(), (row.frames - 1) * 2 / 3 + 1) << row.path;
    EXPECT_TRUE(joints.allFinite()) << row.path;
    total_frames += clip.NumFrames();
  }
  EXPECT_EQ(total_frames, 86854);
}

}  // namespace
}  // namespace comand::mocap
