// Walk and run: a footstep plan along a (possibly curved) root path. Each
// foot lands `reach` ahead of the pelvis and leaves the floor with the heel
// raised until the knee keeps its toe-off bend; the pelvis bobs, sways and
// rotates with the gait phase and the arms swing against the legs. Walking
// has double support (duty > 0.5), running a flight phase (duty < 0.5) and
// stays on the balls of the feet. Speeds, lifts and curves are kept where
// the per-frame joint rotations stay moderate at 20 fps.

#include <algorithm>
#include <cmath>
#include <functional>

#include "pipeline/core/synth/actions.h"
#include "pipeline/core/synth/gait.h"

namespace comand::synth {
namespace {

struct Gait {
  bool run = false;
  double speed = 1.2;          // m/s, steady
  double step_freq = 1.8;      // steps per second (both feet together)
  double duty = 0.6;           // stance share of a stride, per foot
  double heel_frac = 0.12;     // share of stance on the heel rocker
  double toe_frac = 0.4;       // share of stance on the toe rocker
  double reach = 0.28;         // ankle ahead of the pelvis at touchdown (m)
  double lift = 0.07;          // swing apex of the ankle (m)
  double lift_peak = 0.4;      // its place in the swing
  double toe_up = 0.25;        // heel strike: toe above the stance pitch (rad)
  double ball = 0.0;           // stance pitch above flat (rad): run on the ball
  double toe_off_knee = 0.6;   // knee flexion (rad) the heel rise leaves at
                               // lift-off
  double half_width = 0.08;    // plant offset from the path (m)
  double toe_out = 0.08;       // rad
  double low_knee = 0.25;      // stance knee flexion: walk at mid-stance, run
                               // at its lowest (rad)
  double strike_knee = 0.45;   // walk: knee flexion at heel strike (rad)
  double bob = 0.02;           // run: vertical pelvis excursion, half (m);
                               // the walk's follows from its knee angles
  double sway = 0.025;         // lateral pelvis excursion, half (m)
  double pelvis_yaw = 0.08;    // rad
  double pelvis_roll = 0.04;   // rad
  double pelvis_pitch = 0.03;  // rad
  double lean = 0.05;          // trunk lean (rad)
  double arm_swing = 0.35;     // rad, half
  double arm_forward = 0.05;   // mean swing (rad)
  double abduction = 0.15;     // rad
  double elbow = 0.3;          // rad
  double elbow_gain = 0.4;     // extra elbow flexion per rad of forward swing
  double turn_rate = 0.0;      // rad/s of heading change at full speed
  double t_start = -6.0;       // s: gait start (negative: already moving)
  double ramp = 1.0;           // s: speed ramp from standing
  int lead = kLeft;            // foot that lifts first
};

Gait DrawWalk(const Style& style, Rng* rng) {
  Gait g;
  g.speed = rng->Uniform(0.8, 1.3);
  g.step_freq =
      std::clamp(1.2 + 0.6 * g.speed + rng->Uniform(-0.08, 0.08), 1.6, 2.2);
  g.duty = rng->Uniform(0.57, 0.61);
  g.heel_frac = rng->Uniform(0.1, 0.15);
  g.toe_frac = rng->Uniform(0.35, 0.45);
  g.reach = rng->Uniform(0.38, 0.45) * g.speed / g.step_freq;
  g.lift = rng->Uniform(0.05, 0.09);
  g.lift_peak = rng->Uniform(0.25, 0.35);
  g.toe_up = rng->Uniform(0.15, 0.3);
  g.toe_off_knee = rng->Uniform(0.7, 0.85);
  g.half_width = rng->Uniform(0.06, 0.1);
  g.toe_out = style.toe_out;
  g.low_knee = rng->Uniform(0.35, 0.45);
  g.strike_knee = rng->Uniform(0.4, 0.5);
  g.sway = rng->Uniform(0.015, 0.035) * style.energy;
  g.pelvis_yaw = rng->Uniform(0.05, 0.12) * style.energy;
  g.pelvis_roll = rng->Uniform(0.02, 0.05);
  g.pelvis_pitch = rng->Uniform(0.0, 0.05);
  g.lean = style.lean + rng->Uniform(0.0, 0.05);
  g.arm_swing = rng->Uniform(0.2, 0.5) * style.energy;
  g.arm_forward = rng->Uniform(0.0, 0.12);
  g.abduction = style.arm_abduction;
  g.elbow = style.elbow_flex;
  g.elbow_gain = rng->Uniform(0.2, 0.6);
  return g;
}

Gait DrawRun(const Style& style, Rng* rng) {
  Gait g;
  g.run = true;
  g.speed = rng->Uniform(2.0, 2.7);
  g.step_freq =
      std::clamp(2.55 + 0.15 * g.speed + rng->Uniform(-0.1, 0.1), 2.7, 3.3);
  g.duty = rng->Uniform(0.3, 0.36);
  g.heel_frac = 0.15;
  g.toe_frac = rng->Uniform(0.55, 0.65);
  g.ball = rng->Uniform(0.15, 0.3);
  g.reach = rng->Uniform(0.2, 0.26) * g.speed / g.step_freq;
  g.lift = rng->Uniform(0.06, 0.12) * style.energy;
  g.lift_peak = rng->Uniform(0.4, 0.5);
  g.toe_up = rng->Uniform(0.0, 0.1);
  g.toe_off_knee = rng->Uniform(0.45, 0.6);
  g.half_width = rng->Uniform(0.04, 0.08);
  g.toe_out = 0.5 * style.toe_out;
  g.low_knee = rng->Uniform(0.85, 1.0);
  g.bob = rng->Uniform(0.02, 0.03);
  g.sway = rng->Uniform(0.005, 0.015);
  g.pelvis_yaw = rng->Uniform(0.08, 0.15) * style.energy;
  g.pelvis_roll = rng->Uniform(0.02, 0.05);
  g.pelvis_pitch = rng->Uniform(0.05, 0.12);
  g.lean = rng->Uniform(0.1, 0.22);
  g.arm_swing = rng->Uniform(0.35, 0.6) * style.energy;
  g.arm_forward = rng->Uniform(0.1, 0.25);
  g.abduction = rng->Uniform(0.15, 0.3);
  g.elbow = rng->Uniform(1.3, 1.7);
  g.elbow_gain = rng->Uniform(0.1, 0.3);
  return g;
}

// Gait phase in strides: foot k touches down at phase k/2 + n.
class Phase {
 public:
  Phase(const Gait& g)
      : t_start_(g.t_start),
        stride_freq_(0.5 * g.step_freq),
        start_(0.5 * g.lead + g.duty + 1e-9) {}
  double At(double t) const {
    return start_ + std::max(0.0, t - t_start_) * stride_freq_;
  }
  double Time(double phase) const {
    return t_start_ + (phase - start_) / stride_freq_;
  }
  double start() const { return start_; }

 private:
  double t_start_, stride_freq_, start_;
};

// Lift-off pitch of a foot whose toe is at `toe`: the heel rises until the
// leg from `hip` keeps the knee bent by `knee` (rad), as real toe-off does.
double ToeOffPitch(int side,
                   const Vec3& hip,
                   const Vec3& toe,
                   double yaw,
                   double knee,
                   double stance_pitch) {
  const double target = LegReach(side, knee);
  // The hip-ankle distance falls as the pitch grows.
  double lo = stance_pitch + 0.2, hi = stance_pitch + 1.05;
  if ((hip - AnkleFromToe(side, toe, yaw, lo)).norm() <= target) return lo;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((hip - AnkleFromToe(side, toe, yaw, mid)).norm() > target ? lo : hi) = mid;
  }
  return hi;
}

// The pitch at which `step` of foot `side` leaves the floor: the toe-off
// pitch that keeps the leg within reach of the hip at lift-off.
double LiftPitch(int side,
                 const Gait& g,
                 const RootPath& path,
                 const std::function<double(double)>& height,
                 const Footstep& step) {
  const double yaw = path.Yaw(step.t_up);
  const Vec3 hip = path.Position(step.t_up) +
                   SideSign(side) * HipWidth(side) * LeftOf(yaw) +
                   Vec3(0.0, height(step.t_up), 0.0);
  const Vec3 toe =
      ToeFromAnkle(side, step.ankle, step.yaw, StancePitch(side, step));
  return ToeOffPitch(
      side, hip, toe, step.yaw, g.toe_off_knee, StancePitch(side, step));
}

// The standing plant of foot `side` before the gait; `*n` is the gait cycle
// of its stance (phase offset + n), the one before its first step.
Footstep StandingPlant(int side,
                       const Gait& g,
                       const Phase& phase,
                       double stand_half_width,
                       const Style& style,
                       double* n) {
  const double s = SideSign(side);
  const double offset = 0.5 * side;  // touchdown phase of this foot
  Footstep stand;
  stand.ankle = Vec3(s * stand_half_width, kAnkleHeight, -0.02);
  stand.yaw = s * style.toe_out;
  // The stance that holds the gait start, if this foot is on the floor then.
  *n = std::floor(phase.start() - offset);
  if (phase.start() < offset + *n + g.duty) {
    stand.t_heel_off = phase.Time(offset + *n + g.duty * (1.0 - g.toe_frac));
    stand.t_up = phase.Time(offset + *n + g.duty);
  } else {  // the leading foot: lifts at the start, heel first
    stand.t_up = phase.Time(phase.start());
    stand.t_heel_off = stand.t_up - 0.2;
  }
  return stand;
}

// The gait step of foot `side` that touches down at phase `down`, after
// `prev` (pitch_up is left to the caller).
Footstep GaitStep(int side,
                  const Gait& g,
                  const Phase& phase,
                  const RootPath& path,
                  double down,
                  const Footstep& prev) {
  const double s = SideSign(side);
  const double flat = FlatPitch(side);
  const double ms = g.reach * 0.5 * g.step_freq / g.speed;  // pelvis over ankle
  Footstep step;
  step.t_down = phase.Time(down);
  step.t_flat = phase.Time(down + g.duty * g.heel_frac);
  step.t_heel_off = phase.Time(down + g.duty * (1.0 - g.toe_frac));
  step.t_up = phase.Time(down + g.duty);
  // Planted a step length ahead, so the pelvis passes over it at `ms`.
  const double yaw = path.Yaw(phase.Time(down + ms));
  step.ankle = path.Position(step.t_down) + g.reach * Forward(yaw) +
               s * g.half_width * LeftOf(yaw);
  step.stance_pitch = flat + g.ball;
  step.ankle.y() = PlantedAnkleHeight(side, step.stance_pitch);
  step.yaw = yaw + s * g.toe_out;
  step.pitch_down = step.stance_pitch - g.toe_up;
  step.lift = g.lift;
  step.lift_peak = g.lift_peak;
  // A runner's foot must not arrive early: it would wait ahead of the
  // hip and straighten the knee before touchdown.
  step.lift_frac = 0.0;
  step.drop_frac = g.run ? 0.0 : 0.08;
  // The swing leaves the floor at about the pelvis speed.
  const Vec3 off = AnkleFromToe(
      side,
      ToeFromAnkle(side, prev.ankle, prev.yaw, StancePitch(side, prev)),
      prev.yaw,
      prev.pitch_up);
  const double travel =
      std::hypot(step.ankle.x() - off.x(), step.ankle.z() - off.z());
  const double pelvis_speed =
      (path.Position(prev.t_up + 0.01) - path.Position(prev.t_up)).norm() /
      0.01;
  step.swing_start_rate =
      std::clamp((g.run ? 0.5 : 1.1) * pelvis_speed *
                     (step.t_down - prev.t_up) / std::max(travel, 1e-3),
                 0.0,
                 1.5);
  return step;
}

// The footsteps of one foot: a standing plant, then gait steps until well
// past the end of the clip. `height(t)` is the nominal pelvis height.
std::vector<Footstep> PlanFoot(int side,
                               const Gait& g,
                               const Phase& phase,
                               const RootPath& path,
                               const std::function<double(double)>& height,
                               double stand_half_width,
                               const Style& style,
                               double t_end) {
  const double offset = 0.5 * side;  // touchdown phase of this foot
  std::vector<Footstep> steps;
  double n = 0.0;
  Footstep stand = StandingPlant(side, g, phase, stand_half_width, style, &n);
  stand.pitch_up = LiftPitch(side, g, path, height, stand);
  steps.push_back(stand);
  for (n += 1.0;; n += 1.0) {
    const double down = offset + n;
    if (phase.Time(down) > t_end + 1.0) break;
    Footstep step = GaitStep(side, g, phase, path, down, steps.back());
    step.pitch_up = LiftPitch(side, g, path, height, step);
    steps.push_back(step);
  }
  return steps;
}

void BuildGait(const Gait& g, const ActionContext& ctx, ActionClip* clip) {
  const Style& style = ctx.style;
  const double t_end = ctx.Duration();
  auto speed = [&g](double t) {
    return g.speed * Ramp(t, g.t_start, g.t_start + g.ramp);
  };
  auto turn = [&](double t) { return g.turn_rate * speed(t) / g.speed; };
  const RootPath path(std::min(g.t_start, 0.0) - 1.0,
                      t_end + 3.0,
                      Vec3::Zero(),
                      0.0,
                      speed,
                      turn);
  const Phase phase(g);
  // Pelvis heights: lowest/highest where the gait puts them (walk: lowest
  // in double support, where the legs span a step; run: lowest at
  // mid-stance). EnforceLegReach trims what the geometry cannot reach.
  const double ms = g.reach * 0.5 * g.step_freq / g.speed;
  double low = StandingRootHeight(g.half_width, g.low_knee);
  double high = low + 2.0 * g.bob;
  if (!g.run) {
    high = StandingRootHeight(g.half_width, g.low_knee);
    low = std::min(high,
                   StandingRootHeight(g.half_width, g.strike_knee, g.reach));
  }
  const double stand =
      StandingRootHeight(style.half_width, style.knee_flex, -0.02);
  const double mean = 0.5 * (low + high), half = 0.5 * (high - low);
  auto height = [&](double t) {
    const double c2 = std::cos(4.0 * kPi * (phase.At(t) - ms));  // step cycle
    return Lerp(stand, mean + (g.run ? -half : half) * c2, speed(t) / g.speed);
  };
  std::array<std::vector<Footstep>, 2> steps;
  for (int side : {kLeft, kRight}) {
    steps[side] =
        PlanFoot(side, g, phase, path, height, style.half_width, style, t_end);
  }
  clip->frames.assign(ctx.num_frames, StandingPose(style));
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    const double amp = speed(t) / g.speed;
    const double ph = phase.At(t);
    const double c1 = std::cos(2.0 * kPi * ph);           // stride cycle
    const double c_ms = std::cos(2.0 * kPi * (ph - ms));  // left over ankle
    const double yaw = path.Yaw(t);
    BodyTargets& b = clip->frames[f];
    b.root = path.Position(t) + amp * g.sway * c_ms * LeftOf(yaw);
    b.root.y() = height(t);
    b.yaw = yaw - amp * g.pelvis_yaw * c1;
    b.pitch = amp * g.pelvis_pitch;
    b.roll = amp * g.pelvis_roll * c_ms;
    b.spine_pitch = Lerp(style.lean, g.lean, amp) - b.pitch;
    b.spine_yaw = 1.3 * amp * g.pelvis_yaw * c1;
    b.head_yaw = -0.3 * amp * g.pelvis_yaw * c1;
    b.head_pitch = style.head_pitch - 0.5 * amp * g.lean;
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      const double swing = amp * (g.arm_forward + s * -g.arm_swing * c1);
      ArmTarget& arm = b.arm[side];
      arm.upper_dir = ArmDirection(
          side, swing, Lerp(style.arm_abduction, g.abduction, amp));
      arm.bend_dir = Vec3(-s * 0.3, 0.0, 1.0).normalized();
      arm.elbow_flex = Lerp(style.elbow_flex, g.elbow, amp) +
                       amp * g.elbow_gain * std::max(0.0, swing);
    }
    AddIdleMotion(t, style, 1.0 - amp, &b);
  }
  ApplyFootsteps(steps, &clip->frames, &clip->contacts);
  SynthParameters& p = clip->params;
  p.start_delay_s = std::max(0.0, g.t_start);
  p.step_frequency_hz = g.step_freq;
  p.speed_mps = g.speed;
  p.turn_rate_dps = g.turn_rate / kDeg;
}

// Curved paths for some clips, a standing start for some walks.
void DrawPath(const ActionContext& ctx,
              bool allow_standing_start,
              double max_rate,
              Rng* rng,
              Gait* g) {
  g->lead = rng->Chance(0.5) ? kLeft : kRight;
  // Curves turn by at most 60° over the clip: HumanML3D's rotations are
  // swings from the raw offsets in the frame-0 facing, and they grow
  // ill-conditioned (large 6D steps for small motions) as the heading moves
  // away from it; facing back along the start they are singular.
  if (rng->Chance(0.4)) {
    const double rate =
        std::min(rng->Uniform(0.4, 1.0) * max_rate, 60.0 / ctx.Duration());
    g->turn_rate = rate * kDeg * rng->Sign();
  }
  if (allow_standing_start && ctx.Duration() > 3.0 && rng->Chance(0.4)) {
    g->t_start = rng->Uniform(0.2, std::min(1.0, ctx.Duration() - 2.5));
    g->ramp = 2.0 / g->step_freq;
  }
}

}  // namespace

void BuildWalk(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  Gait g = DrawWalk(ctx.style, rng);
  DrawPath(ctx, /*allow_standing_start=*/true, /*max_rate=*/12.0, rng, &g);
  BuildGait(g, ctx, clip);
  clip->params.variant = g.t_start > 0.0 ? "standing_start" : "walking";
  if (g.turn_rate != 0.0)
    clip->params.variant += g.turn_rate > 0 ? "_curve_left" : "_curve_right";
}

void BuildRun(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  Gait g = DrawRun(ctx.style, rng);
  DrawPath(ctx, /*allow_standing_start=*/false, /*max_rate=*/10.0, rng, &g);
  BuildGait(g, ctx, clip);
  clip->params.variant = "running";
  if (g.turn_rate != 0.0)
    clip->params.variant += g.turn_rate > 0 ? "_curve_left" : "_curve_right";
}

}  // namespace comand::synth
