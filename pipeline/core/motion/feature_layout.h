#pragma once
// The 263-dim HumanML3D feature layout (humanml3d-format.md §7) as constants.
// Header-only: plain index arithmetic shared by features, recover and stats.

#include <array>

#include "pipeline/core/motion/skeleton.h"

namespace comand::motion {

// Feature width for the 22-joint skeleton: 4 + 9·21 + 3·22 + 4 = 263.
constexpr int kFeatureDim = 4 + 9 * (kNumJoints - 1) + 3 * kNumJoints + 4;
static_assert(kFeatureDim == 263, "HumanML3D features are 263-dim");

constexpr int kRootRotVelDim =
    0;  // root angular velocity about Y (rad/frame, half-angle)
constexpr int kRootLinVelBegin =
    1;                        // root linear velocity x, z (m/frame), dims 1–2
constexpr int kRootYDim = 3;  // root height (m)
constexpr int kRicBegin = 4;  // RIC positions of joints 1..21, dims 4–66
constexpr int kRot6dBegin =
    kRicBegin + 3 * (kNumJoints - 1);  // 67: 6D of joints 1..21
constexpr int kLocalVelBegin =
    kRot6dBegin + 6 * (kNumJoints - 1);  // 193: joints 0..21
constexpr int kContactBegin =
    kLocalVelBegin + 3 * kNumJoints;  // 259: 4 foot contacts
static_assert(kContactBegin + 4 == kFeatureDim, "layout must add up to 263");

// First RIC / rot6d dim of joint j (1..21), first local-velocity dim of joint j
// (0..21).
constexpr int RicIndex(int joint) { return kRicBegin + 3 * (joint - 1); }
constexpr int Rot6dIndex(int joint) { return kRot6dBegin + 6 * (joint - 1); }
constexpr int LocalVelIndex(int joint) { return kLocalVelBegin + 3 * joint; }

// Contact dims in order: left ankle (7), left foot (10), right ankle (8),
// right foot (11).
constexpr std::array<int, 4> kContactJoints = {7, 10, 8, 11};

// One of the 7 feature groups that Std.npy makes constant (§10).
struct FeatureGroup {
  const char* name;  // "root_rot_vel", "root_lin_vel", "root_y", "ric", ...
  int begin;         // first dim
  int end;           // one past the last dim
};
constexpr std::array<FeatureGroup, 7> kFeatureGroups = {{
    {"root_rot_vel", kRootRotVelDim, kRootRotVelDim + 1},
    {"root_lin_vel", kRootLinVelBegin, kRootLinVelBegin + 2},
    {"root_y", kRootYDim, kRootYDim + 1},
    {"ric", kRicBegin, kRot6dBegin},
    {"rot6d", kRot6dBegin, kLocalVelBegin},
    {"local_vel", kLocalVelBegin, kContactBegin},
    {"contacts", kContactBegin, kFeatureDim},
}};

}  // namespace comand::motion
