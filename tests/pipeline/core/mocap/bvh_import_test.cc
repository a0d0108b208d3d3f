#include "pipeline/core/mocap/bvh_import.h"

#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "tests/testing/test_util.h"

namespace comand::mocap {
namespace {

std::string CheckError(const BvhImportOptions& options) {
  try {
    options.Check("cfg.yaml", "ingest");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// One joint "Hips" with 3 frames at 10 fps, positions only.
std::string HipsOnlyBvh(int frames) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition "
      "Yposition Zposition\n"
      "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: 0.1\n";
  for (int t = 0; t < frames; ++t) text += std::to_string(100 * t) + " 0 0\n";
  return text;
}

TEST(BvhImportOptions, DefaultsPass) {
  BvhImportOptions options;
  EXPECT_NO_THROW(options.Check("cfg.yaml", "ingest"));
  options.mapping_spec = {"head=Neck"};
  EXPECT_NO_THROW(options.Check("cfg.yaml", "ingest"));
  EXPECT_EQ(MappingFromOptions(options, "cfg.yaml", "ingest")
                .targets[15][0]
                .bvh_joint,
            "Neck");
}

TEST(BvhImportOptions, RejectsEachRule) {
  BvhImportOptions options;
  options.scale = 0.0;
  EXPECT_EQ(CheckError(options),
            "cfg.yaml: ingest.scale: must be a finite number > 0, got 0");
  options = BvhImportOptions();
  options.target_fps = -20.0;
  EXPECT_EQ(
      CheckError(options),
      "cfg.yaml: ingest.target_fps: must be a finite number > 0, got -20");
  options = BvhImportOptions();
  options.mapping = "cmu";
  EXPECT_EQ(CheckError(options),
            "cfg.yaml: ingest.mapping: unknown joint mapping 'cmu' (expected "
            "bandai or humanml3d)");
  options = BvhImportOptions();
  options.mapping_spec = {"neck=Neck", "head"};
  EXPECT_EQ(CheckError(options),
            "cfg.yaml: ingest.mapping_spec[1]: expected 'target=BvhJoint' or "
            "'target=w*A+w*B' "
            "in 'head'");
  options = BvhImportOptions();
  options.mapping = "";
  options.mapping_spec = {"pelvis=Hips"};
  EXPECT_EQ(CheckError(options).substr(0, 71),
            "cfg.yaml: ingest.mapping_spec: targets not set: left_hip, "
            "right_hip, sp");
}

TEST(LoadBvhAsHumanMl3dJoints, CustomMappingScaleAndRate) {
  const std::string path = testing::TestDir() + "/hips.bvh";
  WriteFileAtomic(path, HipsOnlyBvh(5));  // x = 0, 100, ..., 400 cm at 10 fps
  BvhImportOptions options;
  options.mapping = "";
  for (const char* name : motion::kJointNames) {
    options.mapping_spec.push_back(std::string(name) + "=Hips");
  }
  const RowMatrixXd joints = LoadBvhAsHumanMl3dJoints(path, options);
  ASSERT_EQ(joints.rows(), 9);  // upsampled: 4 s · 20 fps + 1
  ASSERT_EQ(joints.cols(), 66);
  EXPECT_DOUBLE_EQ(joints(1, 0), 0.5);  // t = 0.05 s, halfway to 1 m
  EXPECT_DOUBLE_EQ(joints(8, 63), 4.0);
  options.scale = 1.0;
  options.target_fps = 10.0;
  EXPECT_DOUBLE_EQ(LoadBvhAsHumanMl3dJoints(path, options)(4, 3), 400.0);
}

TEST(LoadBvhAsHumanMl3dJoints, ThrowsNamingTheFile) {
  const std::string path = testing::TestDir() + "/hips.bvh";
  WriteFileAtomic(path, HipsOnlyBvh(5));
  try {
    LoadBvhAsHumanMl3dJoints(path, BvhImportOptions());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ": joint mapping bandai: left_hip: no BVH joint named "
                  "'UpperLeg_L' (the "
                  "file has Hips)");
  }
  WriteFileAtomic(path, HipsOnlyBvh(0));
  BvhImportOptions options;
  options.mapping = "";
  for (const char* name : motion::kJointNames) {
    options.mapping_spec.push_back(std::string(name) + "=Hips");
  }
  try {
    LoadBvhAsHumanMl3dJoints(path, options);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": Frames: the clip has no frames");
  }
}

}  // namespace
}  // namespace comand::mocap
