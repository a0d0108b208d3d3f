#include "pipeline/core/mocap/mapping.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::mocap {
namespace {

std::string MappingError(const std::vector<std::string>& spec,
                         const JointMapping* base = nullptr) {
  try {
    ParseJointMapping(spec, "cfg.yaml", "bvh.mapping_spec", base);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(BuiltinMapping, Bandai) {
  const JointMapping mapping =
      BuiltinMapping("bandai", "cfg.yaml", "bvh.mapping");
  EXPECT_EQ(mapping.name, "bandai");
  ASSERT_EQ(mapping.targets[motion::kPelvis].size(), 1u);
  EXPECT_EQ(mapping.targets[motion::kPelvis][0].bvh_joint, "Hips");
  EXPECT_EQ(mapping.targets[motion::kRightWrist][0].bvh_joint, "Hand_R");
  const std::vector<JointSource>& spine2 = mapping.targets[motion::kSpine2];
  ASSERT_EQ(spine2.size(), 2u);
  EXPECT_EQ(spine2[0].bvh_joint, "Spine");
  EXPECT_EQ(spine2[0].weight, 0.5);
  EXPECT_EQ(spine2[1].bvh_joint, "Chest");
  EXPECT_EQ(spine2[1].weight, 0.5);
  EXPECT_EQ(FormatJointMapping(mapping)[6], "spine2=0.5*Spine+0.5*Chest");
  EXPECT_EQ(FormatJointMapping(mapping)[0], "pelvis=Hips");
}

TEST(BuiltinMapping, ThrowsOnUnknownName) {
  try {
    BuiltinMapping("cmu", "cfg.yaml", "bvh.mapping");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cfg.yaml: bvh.mapping: unknown joint mapping 'cmu' (expected "
              "bandai or humanml3d)");
  }
}

TEST(ParseJointMapping, RoundTripsAndOverrides) {
  const JointMapping bandai = BuiltinMapping("bandai", "", "");
  const std::vector<std::string> spec = FormatJointMapping(bandai);
  const JointMapping parsed = ParseJointMapping(spec, "cfg.yaml", "m");
  EXPECT_EQ(FormatJointMapping(parsed), spec);
  const JointMapping overridden = ParseJointMapping(
      {" head = 1.5 * Head + -0.5*Neck "}, "cfg.yaml", "m", &bandai);
  EXPECT_EQ(overridden.name, "custom");
  EXPECT_EQ(FormatJointMapping(overridden)[motion::kHead],
            "head=1.5*Head+-0.5*Neck");
  EXPECT_EQ(FormatJointMapping(overridden)[motion::kNeck], "neck=Neck");
}

TEST(ParseJointMapping, ThrowsOnBadLines) {
  const JointMapping bandai = BuiltinMapping("bandai", "", "");
  EXPECT_EQ(
      MappingError({"spine2=Spine", "spine=Spine"}, &bandai),
      "cfg.yaml: bvh.mapping_spec[1]: unknown target 'spine' (expected one of "
      "pelvis, "
      "left_hip, right_hip, spine1, left_knee, right_knee, spine2, left_ankle, "
      "right_ankle, "
      "spine3, left_foot, right_foot, neck, left_collar, right_collar, head, "
      "left_shoulder, right_shoulder, left_elbow, right_elbow, left_wrist, "
      "right_wrist) in "
      "'spine=Spine'");
  EXPECT_EQ(
      MappingError({"head=Head", "head=Neck"}, &bandai),
      "cfg.yaml: bvh.mapping_spec[1]: target 'head' set twice in 'head=Neck'");
  EXPECT_EQ(MappingError({"spine2=0.5*Spine+0.4*Chest"}, &bandai),
            "cfg.yaml: bvh.mapping_spec[0]: weights sum to 0.9, expected 1 in "
            "'spine2=0.5*Spine+0.4*Chest'");
  EXPECT_EQ(MappingError({"spine2=half*Spine+0.5*Chest"}, &bandai),
            "cfg.yaml: bvh.mapping_spec[0]: expected a number before '*', got "
            "'half' in "
            "'spine2=half*Spine+0.5*Chest'");
  EXPECT_EQ(MappingError({"spine2=Spine+"}, &bandai),
            "cfg.yaml: bvh.mapping_spec[0]: expected a BVH joint name, got '' "
            "in 'spine2=Spine+'");
  EXPECT_EQ(MappingError({"pelvis Hips"}, &bandai),
            "cfg.yaml: bvh.mapping_spec[0]: expected 'target=BvhJoint' or "
            "'target=w*A+w*B' in "
            "'pelvis Hips'");
  std::vector<std::string> spec = FormatJointMapping(bandai);
  spec.erase(spec.begin() + 6);
  spec.pop_back();
  EXPECT_EQ(MappingError(spec),
            "cfg.yaml: bvh.mapping_spec: targets not set: spine2, right_wrist");
}

TEST(ResolveMapping, ThrowsOnMissingBvhJoint) {
  BvhClip clip;
  clip.joints.resize(2);
  clip.joints[0].name = "Hips";
  clip.joints[1].name = "Spine";
  clip.joints[1].parent = 0;
  try {
    ResolveMapping(BuiltinMapping("bandai", "", ""), clip, "clip.bvh");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "clip.bvh: joint mapping bandai: left_hip: no BVH joint named "
              "'UpperLeg_L' (the "
              "file has Hips, Spine)");
  }
}

TEST(ApplyMapping, BlendsAndScales) {
  ResolvedMapping mapping;
  for (int j = 0; j < motion::kNumJoints; ++j) mapping.terms[j] = {{0, 1.0}};
  mapping.terms[motion::kSpine2] = {{0, 0.5}, {1, 0.5}};
  RowMatrixXd world(2, 6);                // 2 frames, 2 BVH joints
  world << 100, 200, 300, 300, 400, 500,  //
      0, 0, 0, 10, 20, 30;
  const RowMatrixXd joints = ApplyMapping(mapping, world, 0.01);
  ASSERT_EQ(joints.rows(), 2);
  ASSERT_EQ(joints.cols(), 66);
  EXPECT_NEAR(joints(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(joints(0, 3 * motion::kSpine2 + 1), 3.0, 1e-15);
  EXPECT_NEAR(joints(1, 3 * motion::kSpine2 + 2), 0.15, 1e-15);
}

}  // namespace
}  // namespace comand::mocap
