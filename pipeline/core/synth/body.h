#pragma once
// Internal to comand_synth: the posable body of the synthetic generator.
//
// An action builder describes each frame as BodyTargets (where the pelvis,
// the feet and the arms should be); SolvePose turns them into joint
// rotations on the HumanML3D target skeleton (skeleton.h) with exact bone
// lengths: analytic two-bone IK for the legs (the ankle lands exactly on its
// target, so a planted foot cannot slide), direction-driven or IK-driven
// arms, and forward kinematics along kParents.
//
// Rotations follow the BVH convention: joint j's rotation turns the offsets
// of its children. world_from_joint[j] = world_from_joint[parent] ·
// parent_from_joint[j], and position[c] = position[parent] +
// world_from_joint[parent] · TargetOffset(c). The rest pose (all rotations
// the identity) is the raw-offset pose of humanml3d-format.md §2: legs and
// arms straight down, hips and collars sideways, feet and head forward.
//
// Frames: the action frame is Y up, metres, the body starting at the origin
// facing +Z with its left side at +X (humanml3d-format.md §1); the "trunk
// frame" is the world rotation of the upper spine without the anatomical
// neck tilt, in which arm directions are given.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pipeline/core/motion/skeleton.h"
#include "pipeline/core/synth/curves.h"

namespace comand::synth {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using motion::kNumJoints;

constexpr int kLeft = 0;   // index of the left limb in BodyTargets arrays
constexpr int kRight = 1;  // index of the right limb
// +1 for the left side (+X in the body frame), −1 for the right.
inline double SideSign(int side) { return side == kLeft ? 1.0 : -1.0; }

constexpr double kAnkleHeight = 0.045;  // m: ankle above the floor, foot flat
// The IK never straightens the knee further: near full extension the knee
// angle races for tiny changes of hip-ankle distance.
constexpr double kMinKneeFlex = 15.0 * kDeg;
constexpr double kMaxKneeFlex = 150.0 * kDeg;  // nor bends more

// Rotation about +Y (heading), +X (pitch, + tips +Y towards +Z) and +Z.
Mat3 RotX(double angle);
Mat3 RotY(double angle);
Mat3 RotZ(double angle);
// Horizontal unit forward and left vectors of a heading (rad, 0 = +Z).
inline Vec3 Forward(double yaw) { return {std::sin(yaw), 0.0, std::cos(yaw)}; }
inline Vec3 LeftOf(double yaw) { return {std::cos(yaw), 0.0, -std::sin(yaw)}; }

// Target bone lengths (m) of the left/right thigh, shin, foot, upper arm,
// forearm (kTargetBoneLengths of the child joint).
double ThighLength(int side);
double ShinLength(int side);
double FootLength(int side);
double UpperArmLength(int side);
double ForearmLength(int side);
// Lateral offset (m, > 0) of the hip joint from the pelvis.
double HipWidth(int side);

// Pitch (rad) of a flat foot: the toe joint on the floor with the ankle at
// kAnkleHeight.
double FlatPitch(int side);
// Toe (foot joint) position of a foot at `ankle` with heading `yaw` and
// pitch `pitch` (+ = toe down), and the inverse.
Vec3 ToeFromAnkle(int side, const Vec3& ankle, double yaw, double pitch);
Vec3 AnkleFromToe(int side, const Vec3& toe, double yaw, double pitch);
// Hip-to-ankle distance (m) at a knee flexion (rad).
double LegReach(int side, double knee_flex);

// One foot: where its ankle is and how the foot is turned.
struct FootTarget {
  Vec3 ankle = Vec3::Zero();  // ankle joint, action frame (m)
  double yaw = 0.0;           // foot heading (rad, + turns left)
  double pitch = 0.0;         // foot bone below horizontal (rad, + toe down)
};

// One arm, in the trunk frame. The forearm direction is upper_dir turned by
// elbow_flex towards bend_dir; with ik_weight > 0 the result is blended with
// a two-bone IK solution that puts the wrist on wrist_target.
struct ArmTarget {
  Vec3 upper_dir{0.0, -1.0, 0.0};  // unit, shoulder → elbow
  Vec3 bend_dir{0.0, 0.0, 1.0};    // forearm bend direction; not ∥ upper_dir
  double elbow_flex = 0.2;         // rad, 0 = straight
  double elevation = 0.0;          // collar: raises the shoulder (rad, + = up)
  double protraction = 0.0;        // collar: moves the shoulder forward (rad)
  Vec3 wrist_target = Vec3::Zero();  // action frame (m), used if ik_weight > 0
  Vec3 elbow_hint{0.0, -1.0, -0.3};  // trunk frame: where the elbow points
  double ik_weight = 0.0;            // 0 = directions only, 1 = IK only
};

// The whole body at one frame.
struct BodyTargets {
  Vec3 root = Vec3::Zero();  // pelvis joint, action frame (m)
  double yaw = 0.0;          // pelvis heading (rad, + turns left)
  double pitch = 0.0;        // pelvis forward tilt (rad)
  double roll = 0.0;         // pelvis side tilt (rad, + raises the left hip)
  double spine_pitch = 0.0;  // trunk bend over spine1..3: forward (rad)
  double spine_roll = 0.0;   // sideways (rad, + leans right)
  double spine_yaw = 0.0;    // twist (rad, + turns the chest left)
  double head_pitch = 0.0;   // neck: + looks down (rad)
  double head_yaw = 0.0;     // neck: + looks left (rad)
  double knee_pelvis_weight = 0.5;  // knee plane: pelvis vs foot heading
  std::array<FootTarget, 2> foot;   // [left, right]
  std::array<ArmTarget, 2> arm;     // [left, right]
};

// A solved frame: root translation, per-joint rotations and positions.
struct SolvedPose {
  Vec3 root = Vec3::Zero();                // pelvis position (m)
  std::array<Mat3, kNumJoints> world;      // world_from_joint
  std::array<Mat3, kNumJoints> local;      // parent_from_joint (root: world)
  std::array<Vec3, kNumJoints> positions;  // joint positions (m)
};

// World rotation of the pelvis and of the trunk (upper spine) of `targets`.
Mat3 PelvisRotation(const BodyTargets& targets);
// Hip joint position of `side` for `targets`.
Vec3 HipPosition(const BodyTargets& targets, int side);

// Joint rotations and positions for one frame (exact bone lengths).
SolvedPose SolvePose(const BodyTargets& targets);

// Positions from a root translation and parent_from_joint rotations (FK).
std::array<Vec3, kNumJoints> ForwardKinematics(
    const Vec3& root, const std::array<Mat3, kNumJoints>& local);

// Keeps every leg within reach, frame by frame: a leg whose foot is planted
// (`planted[t][side]`) lowers the pelvis until the knee keeps kMinKneeFlex;
// a free leg has its ankle target pulled towards the hip instead.
void EnforceLegReach(const std::vector<std::array<bool, 2>>& planted,
                     std::vector<BodyTargets>* frames);

// Style of one motion: drawn once, shared by every phase of the action.
struct Style {
  double half_width = 0.11;     // ankle offset from the body centre (m)
  double toe_out = 0.1;         // foot heading away from the body axis (rad)
  double knee_flex = 0.12;      // standing knee flexion (rad): crouch
  double lean = 0.04;           // trunk forward lean (rad)
  double arm_abduction = 0.15;  // resting arms away from the body (rad)
  double elbow_flex = 0.25;     // resting elbow flexion (rad)
  double sway_amp = 0.01;       // idle pelvis sway (m)
  double sway_freq = 0.25;      // idle sway frequency (Hz)
  double sway_phase = 0.0;      // rad
  double head_pitch = 0.0;      // rad
  double energy = 1.0;  // amplitude multiplier of the action, ~0.8–1.2
};
Style DrawStyle(Rng* rng);

// Root height (m) of a standing body whose ankles are `half_width` from the
// centre (and `ankle_forward` ahead of the pelvis) with the given knee
// flexion; ankles at `ankle_height`.
double StandingRootHeight(double half_width,
                          double knee_flex,
                          double ankle_forward = 0.0,
                          double ankle_height = kAnkleHeight);
// Relaxed standing arm.
ArmTarget RestingArm(int side, const Style& style);
// Standing pose at the origin facing +Z, feet flat and planted.
BodyTargets StandingPose(const Style& style);
// Adds a quiet-standing sway and breathing at time t (s), scaled by weight.
void AddIdleMotion(double t,
                   const Style& style,
                   double weight,
                   BodyTargets* targets);
// Arm direction in the trunk frame from a swing angle (+ forward, rad) and
// an abduction (rad, away from the body) for `side`.
Vec3 ArmDirection(int side, double swing, double abduction);
// Unit forearm direction (trunk frame) of a direction-driven arm.
Vec3 ForearmDirection(const ArmTarget& arm);
// Direction-driven arm with these upper-arm and forearm directions (trunk
// frame; need not be unit). `fallback_bend` is used when they are parallel.
ArmTarget ArmFromDirections(const Vec3& upper,
                            const Vec3& fore,
                            const Vec3& fallback_bend = Vec3::UnitZ());
// Blend of two direction-driven arms (bone directions interpolated).
ArmTarget BlendArms(const ArmTarget& a, const ArmTarget& b, double s);
// Action-frame position of a point given in the trunk frame relative to the
// pelvis (approximate: heading and forward lean only).
Vec3 TrunkPoint(const BodyTargets& targets, const Vec3& point);

}  // namespace comand::synth
