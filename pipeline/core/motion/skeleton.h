#pragma once
// The HumanML3D 22-joint skeleton (humanml3d-format.md §2–3): joint names,
// parents, kinematic chains, the raw (rest-direction) offsets and the target
// ("uniform") skeleton the dataset is retargeted to. Y up, metres.

#include <array>

namespace comand::motion {

constexpr int kNumJoints = 22;

enum Joint : int {
  kPelvis = 0,
  kLeftHip = 1,
  kRightHip = 2,
  kSpine1 = 3,
  kLeftKnee = 4,
  kRightKnee = 5,
  kSpine2 = 6,
  kLeftAnkle = 7,
  kRightAnkle = 8,
  kSpine3 = 9,
  kLeftFoot = 10,
  kRightFoot = 11,
  kNeck = 12,
  kLeftCollar = 13,
  kRightCollar = 14,
  kHead = 15,
  kLeftShoulder = 16,
  kRightShoulder = 17,
  kLeftElbow = 18,
  kRightElbow = 19,
  kLeftWrist = 20,
  kRightWrist = 21,
};

// Joint names in index order ("pelvis", "left_hip", ...).
extern const std::array<const char*, kNumJoints> kJointNames;

// Parent of each joint; -1 for the root.
constexpr std::array<int, kNumJoints> kParents = {
    -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};

// Kinematic chains in the order the reference walks them (§2): right leg,
// left leg, spine+head, right arm, left arm. Each parent precedes its child.
struct Chain {
  int size;
  std::array<int, 6> joints;
};
constexpr std::array<Chain, 5> kChains = {{
    {5, {0, 2, 5, 8, 11, -1}},
    {5, {0, 1, 4, 7, 10, -1}},
    {6, {0, 3, 6, 9, 12, 15}},
    {5, {9, 14, 17, 19, 21, -1}},
    {5, {9, 13, 16, 18, 20, -1}},
}};

// Unit rest directions (raw offsets) of each joint's bone (§2).
constexpr std::array<std::array<float, 3>, kNumJoints> kRawOffsets = {{
    {0, 0, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, -1, 0},
    {0, 1, 0},  {0, -1, 0}, {0, -1, 0}, {0, 1, 0},  {0, 0, 1},  {0, 0, 1},
    {0, 1, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 0, 1},  {0, -1, 0}, {0, -1, 0},
    {0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0},
}};

// Target bone lengths in metres (float32 values of §2; joint 0 has none).
constexpr std::array<float, kNumJoints> kTargetBoneLengths = {
    0.0f,        0.10307397f, 0.10988337f, 0.13156824f, 0.39362326f,
    0.39018822f, 0.14319022f, 0.43243313f, 0.42564353f, 0.057364736f,
    0.14338176f, 0.14941902f, 0.21936005f, 0.13748677f, 0.14338283f,
    0.10303923f, 0.13161398f, 0.12298438f, 0.25684002f, 0.26309186f,
    0.26601171f, 0.26987642f};

// Target offset of joint j = raw offset × bone length (float32 product).
std::array<float, 3> TargetOffset(int joint);

// Face joints [right hip, left hip, right shoulder, left shoulder] (§2).
constexpr std::array<int, 4> kFaceJoints = {2, 1, 17, 16};
// Foot joints used for contacts: left [ankle, foot], right [ankle, foot].
constexpr std::array<int, 2> kLeftFootJoints = {7, 10};
constexpr std::array<int, 2> kRightFootJoints = {8, 11};
// Mirror swap lists: right[i] <-> left[i].
constexpr std::array<int, 8> kMirrorRight = {2, 5, 8, 11, 14, 17, 19, 21};
constexpr std::array<int, 8> kMirrorLeft = {1, 4, 7, 10, 13, 16, 18, 20};

}  // namespace comand::motion
