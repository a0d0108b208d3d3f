#include "pipeline/core/synth/body.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace comand::synth {
namespace {

using motion::kParents;

// Anatomical constants of the neutral pose (rad). The raw-offset rest pose
// has the neck bone straight up, the head bone and feet forward and the
// shoulder bones hanging below the collars; these turn it into a human
// posture (checked against HumanML3D 012314 frame 0).
constexpr double kNeckTilt = 0.25;  // neck bone leans forward
constexpr double kHeadUp = 1.0;     // head bone: forward → up-forward
// The shoulder bone leans well out from vertical: pointing straight up it
// would sit near the antiparallel of its rest direction, where HumanML3D's
// swing rotations (qbetween) are ill-conditioned and the 6D features jump.
constexpr double kShoulderTilt = 0.85;     // shoulder bone: from vertical out
constexpr double kShoulderForward = 0.15;  // shoulder bone: slightly forward

Vec3 Offset(int joint) {
  const auto o = motion::TargetOffset(joint);
  return {o[0], o[1], o[2]};
}
double Length(int joint) { return motion::kTargetBoneLengths[joint]; }

// A unit vector perpendicular to unit `u`, as close to `ref` as possible.
Vec3 PerpendicularTowards(const Vec3& u, const Vec3& ref, const Vec3& backup) {
  Vec3 p = ref - ref.dot(u) * u;
  if (p.squaredNorm() < 1e-10) p = backup - backup.dot(u) * u;
  if (p.squaredNorm() < 1e-10) p = u.unitOrthogonal();
  return p.normalized();
}

// Matrix with the given columns.
Mat3 Columns(const Vec3& c0, const Vec3& c1, const Vec3& c2) {
  Mat3 m;
  m.col(0) = c0;
  m.col(1) = c1;
  m.col(2) = c2;
  return m;
}

// Two-bone IK from `base` to `target` with bone lengths l1, l2; the middle
// joint bends towards `bend` (projected perpendicular to the base-target
// line). Returns the unit directions of both bones; the far end lands
// exactly on the target whenever the distance lies within the clamp.
void TwoBoneIk(const Vec3& base,
               const Vec3& target,
               double l1,
               double l2,
               double min_dist,
               double max_dist,
               const Vec3& bend,
               Vec3* dir1,
               Vec3* dir2) {
  Vec3 d = target - base;
  const double dist = d.norm();
  const Vec3 u = dist > 1e-9 ? Vec3(d / dist) : Vec3(0.0, -1.0, 0.0);
  const double dc = std::min(max_dist, std::max(min_dist, dist));
  const Vec3 w = PerpendicularTowards(u, bend, Vec3::UnitZ());
  const double cos_a = (l1 * l1 + dc * dc - l2 * l2) / (2.0 * l1 * dc);
  const double a = std::acos(std::min(1.0, std::max(-1.0, cos_a)));
  *dir1 = std::cos(a) * u + std::sin(a) * w;
  *dir2 = (dc * u - l1 * *dir1).normalized();
}

// Upper-arm and forearm frames (trunk frame) for bone directions d_u, d_f.
// The elbow hinge k = d_u × d_f maps the rest axis −X, so the elbow bends
// about one fixed local axis and the rest pose (arm down, forearm bending
// forward) is the identity.
void ArmFrames(const Vec3& d_u,
               const Vec3& d_f,
               const Vec3& fallback_bend,
               Mat3* upper,
               Mat3* fore) {
  const Vec3 b = PerpendicularTowards(d_u, d_f, fallback_bend);
  const Vec3 k = d_u.cross(b).normalized();
  const double flex = std::atan2(d_f.dot(b), d_f.dot(d_u));
  const Vec3 f = std::cos(flex) * d_u + std::sin(flex) * b;
  *upper = Columns(-k, -d_u, k.cross(d_u));
  *fore = Columns(-k, -f, k.cross(f));
}

Vec3 Nlerp(const Vec3& a, const Vec3& b, double s) {
  const Vec3 v = (1.0 - s) * a + s * b;
  return v.squaredNorm() > 1e-12 ? Vec3(v.normalized()) : b;
}

}  // namespace

Mat3 RotX(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
Mat3 RotY(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
Mat3 RotZ(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}

double ThighLength(int side) { return Length(side == kLeft ? 4 : 5); }
double ShinLength(int side) { return Length(side == kLeft ? 7 : 8); }
double FootLength(int side) { return Length(side == kLeft ? 10 : 11); }
double UpperArmLength(int side) { return Length(side == kLeft ? 18 : 19); }
double ForearmLength(int side) { return Length(side == kLeft ? 20 : 21); }
double HipWidth(int side) { return Length(side == kLeft ? 1 : 2); }

double FlatPitch(int side) {
  return std::asin(kAnkleHeight / FootLength(side));
}

Vec3 ToeFromAnkle(int side, const Vec3& ankle, double yaw, double pitch) {
  const double l = FootLength(side);
  return ankle + l * std::cos(pitch) * Forward(yaw) -
         Vec3(0.0, l * std::sin(pitch), 0.0);
}
Vec3 AnkleFromToe(int side, const Vec3& toe, double yaw, double pitch) {
  const double l = FootLength(side);
  return toe - l * std::cos(pitch) * Forward(yaw) +
         Vec3(0.0, l * std::sin(pitch), 0.0);
}

double LegReach(int side, double knee_flex) {
  const double l1 = ThighLength(side), l2 = ShinLength(side);
  return std::sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(knee_flex));
}

Mat3 PelvisRotation(const BodyTargets& t) {
  return RotY(t.yaw) * RotX(t.pitch) * RotZ(t.roll);
}

Vec3 HipPosition(const BodyTargets& t, int side) {
  return t.root + PelvisRotation(t) * Offset(side == kLeft ? 1 : 2);
}

namespace {

// Places joint j: its parent's position plus the parent's rotation of its
// rest offset.
void Place(int j, SolvedPose* p) {
  p->positions[j] =
      p->positions[kParents[j]] + p->world[kParents[j]] * Offset(j);
}

// The pelvis, spine, neck and head; returns the chest rotation (spine3),
// which the collars hang from.
Mat3 SolveTrunk(const BodyTargets& t, SolvedPose* p) {
  auto& world = p->world;
  p->root = t.root;
  p->positions[0] = t.root;
  world[0] = PelvisRotation(t);
  // Spine: the trunk bend is spread evenly over spine1..3.
  const Mat3 step = RotY(t.spine_yaw / 3.0) * RotX(t.spine_pitch / 3.0) *
                    RotZ(t.spine_roll / 3.0);
  world[3] = world[0] * step;
  world[6] = world[3] * step;
  const Mat3 trunk = world[6] * step;
  world[9] = trunk * RotX(kNeckTilt);
  world[12] = trunk * RotY(t.head_yaw) * RotX(t.head_pitch - kHeadUp);
  world[15] = world[12];
  for (int j : {1, 2, 3, 6, 9, 12, 15}) Place(j, p);
  return trunk;
}

// One leg: exact two-bone IK to the ankle target.
void SolveLeg(const BodyTargets& t, int side, SolvedPose* p) {
  auto& world = p->world;
  const int hip = side == kLeft ? 1 : 2;
  const int knee = hip + 3, ankle = hip + 6, toe = hip + 9;
  const FootTarget& foot = t.foot[side];
  const Vec3 lateral = t.knee_pelvis_weight * LeftOf(t.yaw) +
                       (1.0 - t.knee_pelvis_weight) * LeftOf(foot.yaw);
  const Vec3 u = (foot.ankle - p->positions[hip]).normalized();
  // The knee points along u × lateral: forward for a leg hanging down.
  const Vec3 h = PerpendicularTowards(u, lateral, LeftOf(t.yaw));
  Vec3 thigh, shin;
  TwoBoneIk(p->positions[hip],
            foot.ankle,
            ThighLength(side),
            ShinLength(side),
            LegReach(side, kMaxKneeFlex),
            LegReach(side, kMinKneeFlex),
            u.cross(h),
            &thigh,
            &shin);
  world[hip] = Columns(h, -thigh, h.cross(-thigh));
  world[knee] = Columns(h, -shin, h.cross(-shin));
  world[ankle] = RotY(foot.yaw) * RotX(foot.pitch);
  world[toe] = world[ankle];
  Place(knee, p);
  Place(ankle, p);
  Place(toe, p);
}

// One arm: the collar posture, then the bone directions (blended with IK
// when the target asks).
void SolveArm(const BodyTargets& t,
              int side,
              const Mat3& trunk,
              SolvedPose* p) {
  auto& world = p->world;
  const int collar = side == kLeft ? 13 : 14;
  const int shoulder = collar + 3, elbow = collar + 5, wrist = collar + 7;
  const ArmTarget& arm = t.arm[side];
  const double s = SideSign(side);
  world[collar] = trunk * RotX(kShoulderForward + arm.protraction) *
                  RotZ(s * (kPi - (kShoulderTilt - arm.elevation)));
  Place(collar, p);
  Place(shoulder, p);
  const Vec3 d_u = arm.upper_dir.normalized();
  const Vec3 b = PerpendicularTowards(d_u, arm.bend_dir, Vec3::UnitZ());
  Vec3 upper_dir = d_u;
  Vec3 fore_dir = std::cos(arm.elbow_flex) * d_u + std::sin(arm.elbow_flex) * b;
  if (arm.ik_weight > 0.0) {
    const double l1 = UpperArmLength(side), l2 = ForearmLength(side);
    const Vec3 target =
        trunk.transpose() * (arm.wrist_target - p->positions[shoulder]);
    Vec3 ik_upper, ik_fore;
    TwoBoneIk(Vec3::Zero(),
              target,
              l1,
              l2,
              0.25 * (l1 + l2),
              0.995 * (l1 + l2),
              arm.elbow_hint,
              &ik_upper,
              &ik_fore);
    upper_dir = Nlerp(upper_dir, ik_upper, arm.ik_weight);
    fore_dir = Nlerp(fore_dir, ik_fore, arm.ik_weight);
  }
  Mat3 upper, fore;
  ArmFrames(upper_dir, fore_dir, b, &upper, &fore);
  world[shoulder] = trunk * upper;
  world[elbow] = trunk * fore;
  world[wrist] = world[elbow];
  Place(elbow, p);
  Place(wrist, p);
}

}  // namespace

SolvedPose SolvePose(const BodyTargets& t) {
  SolvedPose p;
  const Mat3 trunk = SolveTrunk(t, &p);
  for (int side : {kLeft, kRight}) SolveLeg(t, side, &p);
  for (int side : {kLeft, kRight}) SolveArm(t, side, trunk, &p);
  p.local[0] = p.world[0];
  for (int j = 1; j < kNumJoints; ++j) {
    p.local[j] = p.world[kParents[j]].transpose() * p.world[j];
  }
  return p;
}

std::array<Vec3, kNumJoints> ForwardKinematics(
    const Vec3& root, const std::array<Mat3, kNumJoints>& local) {
  std::array<Mat3, kNumJoints> world;
  std::array<Vec3, kNumJoints> pos;
  world[0] = local[0];
  pos[0] = root;
  for (int j = 1; j < kNumJoints; ++j) {  // parents precede children
    const int parent = kParents[j];
    world[j] = world[parent] * local[j];
    pos[j] = pos[parent] + world[parent] * Offset(j);
  }
  return pos;
}

namespace {

// How far (m) the pelvis of `f` must come down so every planted leg keeps
// at least kMinKneeFlex.
double ReachExcess(const BodyTargets& f, const std::array<bool, 2>& planted) {
  double excess = 0.0;
  for (int side : {kLeft, kRight}) {
    if (!planted[side]) continue;
    const Vec3 d = f.foot[side].ankle - HipPosition(f, side);
    const double reach = LegReach(side, kMinKneeFlex) - 1e-9;
    const double horizontal2 = d.x() * d.x() + d.z() * d.z();
    const double vertical =
        std::sqrt(std::max(0.0, reach * reach - horizontal2));
    excess = std::max(excess, -d.y() - vertical);  // hip too high by this
  }
  return excess;
}

}  // namespace

void EnforceLegReach(const std::vector<std::array<bool, 2>>& planted,
                     std::vector<BodyTargets>* frames) {
  CHECK_EQ(planted.size(), frames->size());
  const int n = static_cast<int>(frames->size());
  // A smooth dip: the excess, widened by a running max over ±kRadius frames
  // and then averaged with a triangle of the same radius, so the pelvis
  // sinks ahead of time instead of snapping down at the frame a foot lands.
  constexpr int kRadius = 3;
  std::vector<double> excess(n), widened(n, 0.0);
  for (int t = 0; t < n; ++t) excess[t] = ReachExcess((*frames)[t], planted[t]);
  for (int t = 0; t < n; ++t) {
    for (int k = std::max(0, t - kRadius); k <= std::min(n - 1, t + kRadius);
         ++k) {
      widened[t] = std::max(widened[t], excess[k]);
    }
  }
  for (int t = 0; t < n; ++t) {
    double sum = 0.0, weight = 0.0;
    for (int k = -kRadius; k <= kRadius; ++k) {
      const int i = std::min(n - 1, std::max(0, t + k));
      const double w = kRadius + 1.0 - std::abs(k);
      sum += w * widened[i];
      weight += w;
    }
    (*frames)[t].root.y() -= sum / weight;
  }
  for (int t = 0; t < n; ++t) {
    BodyTargets& f = (*frames)[t];
    // Whatever the smooth dip left over, then the free legs: their ankle
    // targets are pulled in along the hip-ankle line.
    f.root.y() -= ReachExcess(f, planted[t]);
    for (int side : {kLeft, kRight}) {
      if (planted[t][side]) continue;
      const Vec3 hip = HipPosition(f, side);
      const Vec3 d = f.foot[side].ankle - hip;
      const double reach = LegReach(side, kMinKneeFlex) - 1e-9;
      if (d.norm() > reach) f.foot[side].ankle = hip + d * (reach / d.norm());
    }
  }
}

Style DrawStyle(Rng* rng) {
  Style s;
  s.half_width = rng->Uniform(0.085, 0.14);
  s.toe_out = rng->Uniform(0.03, 0.2);
  s.knee_flex = rng->Uniform(0.06, 0.25);
  s.lean = rng->Uniform(-0.02, 0.1);
  s.arm_abduction = rng->Uniform(0.1, 0.25);
  s.elbow_flex = rng->Uniform(0.1, 0.4);
  s.sway_amp = rng->Uniform(0.003, 0.015);
  s.sway_freq = rng->Uniform(0.15, 0.4);
  s.sway_phase = rng->Uniform(0.0, 2.0 * kPi);
  s.head_pitch = rng->Uniform(-0.1, 0.15);
  s.energy = rng->Uniform(0.8, 1.2);
  return s;
}

double StandingRootHeight(double half_width,
                          double knee_flex,
                          double ankle_forward,
                          double ankle_height) {
  double height = 1e9;
  for (int side : {kLeft, kRight}) {
    const double lateral = half_width - HipWidth(side);
    const double d = LegReach(side, knee_flex);
    const double vertical = std::sqrt(std::max(
        0.0, d * d - lateral * lateral - ankle_forward * ankle_forward));
    height = std::min(height, ankle_height + vertical);
  }
  return height;
}

Vec3 ArmDirection(int side, double swing, double abduction) {
  const Vec3 abducted(
      SideSign(side) * std::sin(abduction), -std::cos(abduction), 0.0);
  return RotX(-swing) * abducted;
}

Vec3 ForearmDirection(const ArmTarget& arm) {
  const Vec3 d_u = arm.upper_dir.normalized();
  const Vec3 b = PerpendicularTowards(d_u, arm.bend_dir, Vec3::UnitZ());
  return std::cos(arm.elbow_flex) * d_u + std::sin(arm.elbow_flex) * b;
}

ArmTarget ArmFromDirections(const Vec3& upper,
                            const Vec3& fore,
                            const Vec3& fallback_bend) {
  ArmTarget arm;
  arm.upper_dir = upper.normalized();
  const Vec3 f = fore.normalized();
  arm.bend_dir = PerpendicularTowards(arm.upper_dir, f, fallback_bend);
  arm.elbow_flex = std::atan2(f.dot(arm.bend_dir), f.dot(arm.upper_dir));
  return arm;
}

ArmTarget BlendArms(const ArmTarget& a, const ArmTarget& b, double s) {
  // Blend the upper arm, the bend plane and the elbow angle rather than the
  // forearm direction: a hanging and a raised forearm are nearly opposite,
  // and their normalised average would flip through the middle.
  const Vec3 ua = a.upper_dir.normalized(), ub = b.upper_dir.normalized();
  ArmTarget arm;
  arm.upper_dir = Nlerp(ua, ub, s);
  arm.bend_dir = Nlerp(PerpendicularTowards(ua, a.bend_dir, Vec3::UnitZ()),
                       PerpendicularTowards(ub, b.bend_dir, Vec3::UnitZ()),
                       s);
  arm.elbow_flex = Lerp(a.elbow_flex, b.elbow_flex, s);
  arm.elevation = Lerp(a.elevation, b.elevation, s);
  arm.protraction = Lerp(a.protraction, b.protraction, s);
  return arm;
}

Vec3 TrunkPoint(const BodyTargets& t, const Vec3& point) {
  return t.root +
         RotY(t.yaw + t.spine_yaw) * RotX(t.pitch + t.spine_pitch) * point;
}

ArmTarget RestingArm(int side, const Style& style) {
  ArmTarget arm;
  arm.upper_dir = ArmDirection(side, 0.05, style.arm_abduction);
  arm.bend_dir = Vec3(-SideSign(side) * 0.25, 0.0, 1.0).normalized();
  arm.elbow_flex = style.elbow_flex;
  return arm;
}

BodyTargets StandingPose(const Style& style) {
  constexpr double kAnkleForward = -0.02;  // ankles slightly behind the pelvis
  BodyTargets t;
  t.root =
      Vec3(0.0,
           StandingRootHeight(style.half_width, style.knee_flex, kAnkleForward),
           0.0);
  t.spine_pitch = style.lean;
  t.head_pitch = style.head_pitch;
  for (int side : {kLeft, kRight}) {
    const double s = SideSign(side);
    t.foot[side].ankle =
        Vec3(s * style.half_width, kAnkleHeight, kAnkleForward);
    t.foot[side].yaw = s * style.toe_out;
    t.foot[side].pitch = FlatPitch(side);
    t.arm[side] = RestingArm(side, style);
  }
  return t;
}

void AddIdleMotion(double t,
                   const Style& style,
                   double weight,
                   BodyTargets* b) {
  const double w = 2.0 * kPi * style.sway_freq;
  b->root.x() += weight * style.sway_amp * std::sin(w * t + style.sway_phase);
  b->root.z() += weight * 0.5 * style.sway_amp * std::sin(0.7 * w * t + 1.3);
  b->root.y() -=
      weight * 0.004 * (1.0 + std::sin(0.9 * w * t + style.sway_phase));
  b->spine_pitch += weight * 0.012 * std::sin(2.0 * kPi * 0.3 * t);
  b->head_yaw +=
      weight * 0.06 * std::sin(2.0 * kPi * 0.11 * t + style.sway_phase);
  b->head_pitch += weight * 0.03 * std::sin(2.0 * kPi * 0.17 * t + 0.5);
}

}  // namespace comand::synth
