// Squats and sitting down: the feet stay planted while the pelvis travels
// down and back, the trunk leans forward to keep the balance and the knees
// track the toes.

#include <algorithm>
#include <cmath>

#include "pipeline/core/synth/actions.h"

namespace comand::synth {

void BuildSquat(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  Style style = ctx.style;
  style.half_width = rng->Uniform(0.15, 0.24);  // a wide stance from the start
  style.toe_out = rng->Uniform(0.2, 0.45);
  const double depth = std::min(0.45, rng->Uniform(0.25, 0.42) * style.energy);
  const double back = depth * rng->Uniform(0.35, 0.55);
  const double lean = rng->Uniform(0.35, 0.65);
  const double period = rng->Uniform(1.4, 2.8);
  double t0 = rng->Uniform(0.2, 1.0);
  t0 = std::min(t0, std::max(0.1, ctx.Duration() - period - 0.1));
  const int fit =
      std::max(1, static_cast<int>((ctx.Duration() - t0 - 0.1) / period));
  const int reps = rng->Int(std::max(1, fit / 2), std::min(6, fit));
  const int arms_style = rng->Int(0, 2);  // 0 forward, 1 at the chest, 2 down
  const double arm_raise = rng->Uniform(1.3, 1.6);
  KeyTrack amount(0.0);
  for (int r = 0; r < reps; ++r) {
    const double k = t0 + r * period;
    amount.Add(k, 0.0)
        .Add(k + 0.4 * period, 1.0)
        .Add(k + 0.5 * period, 1.0)
        .Add(k + 0.9 * period, 0.0);
  }
  ActionContext wide = ctx;
  wide.style = style;
  FillStanding(wide, clip);
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    const double a = amount(t);
    BodyTargets& b = clip->frames[f];
    b.root.y() -= depth * a;
    b.root.z() -= back * a;
    b.pitch = 0.5 * lean * a;
    b.spine_pitch = style.lean + 0.5 * lean * a;
    b.head_pitch = style.head_pitch - 0.7 * lean * a;
    b.knee_pelvis_weight = 0.2;  // knees over the toes
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      ArmTarget& arm = b.arm[side];
      if (arms_style == 0) {
        arm.upper_dir = ArmDirection(
            side, arm_raise * a, (1.0 - a) * style.arm_abduction + 0.1 * a);
        arm.elbow_flex = (1.0 - a) * style.elbow_flex + 0.1 * a;
      } else if (arms_style == 1) {
        arm.wrist_target = TrunkPoint(b, Vec3(s * 0.05, 0.32, 0.25));
        arm.elbow_hint = Vec3(s * 0.8, -1.0, -0.2);
        arm.ik_weight = 1.0;
      } else {
        arm.upper_dir =
            ArmDirection(side, 0.6 * lean * a, style.arm_abduction + 0.15 * a);
      }
    }
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.repetitions = reps;
  p.cycle_frequency_hz = 1.0 / period;
  p.amplitude = depth;
  p.variant = arms_style == 0   ? "arms_forward"
              : arms_style == 1 ? "hands_at_chest"
                                : "arms_down";
}

void BuildSitDown(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  double sit_time = rng->Uniform(1.2, 2.0);
  sit_time = std::min(sit_time, ctx.Duration() - 0.5);
  double t0 = rng->Uniform(0.3, 2.0);
  t0 = std::min(t0, std::max(0.1, ctx.Duration() - sit_time - 0.4));
  const double seat = rng->Uniform(0.4, 0.5);      // seated pelvis height
  const double back = rng->Uniform(0.3, 0.38);     // pelvis travel back
  const double lean_max = rng->Uniform(0.5, 0.8);  // trunk lean on the way
  const double seated_lean = rng->Uniform(0.0, 0.2);
  const bool lap = rng->Chance(0.3);  // hands in the lap
  FillStanding(ctx, clip);
  const BodyTargets stand = StandingPose(style);
  const double t1 = t0 + sit_time;
  KeyTrack lean(style.lean);
  lean.Add(t0, style.lean)
      .Add(t0 + 0.5 * sit_time, lean_max)
      .Add(t1 + 0.3, seated_lean);
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    const double down = Ramp(t, t0 + 0.1 * sit_time, t1);
    const double rear = Ramp(t, t0, t1 - 0.15 * sit_time);
    const double idle = 1.0 - 0.6 * down;  // seated: less sway
    b.root.y() = Lerp(b.root.y(), seat, down);
    b.root.z() = Lerp(b.root.z(), stand.root.z() - back, rear);
    b.root.x() = Lerp(b.root.x(), 0.0, 1.0 - idle);
    b.pitch = 0.4 * (lean(t) - style.lean);
    b.spine_pitch = lean(t) - b.pitch;
    b.head_pitch =
        style.head_pitch - 0.5 * (lean(t) - seated_lean) * (1.0 - down);
    // Hands reach forward on the way down and come to rest on the thighs.
    const double reach = Bump(t, t0, t1);
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      ArmTarget& arm = b.arm[side];
      arm.upper_dir = ArmDirection(side, 0.7 * reach, style.arm_abduction);
      const Vec3 knee(s * (style.half_width + 0.02),
                      seat + 0.04,
                      stand.foot[side].ankle.z());
      const Vec3 hip = b.root + Vec3(s * HipWidth(side), 0.0, 0.0);
      const Vec3 on_thigh = hip + (lap ? 0.45 : 0.7) * (knee - hip) +
                            Vec3(lap ? -s * 0.08 : 0.0, 0.09, 0.0);
      arm.wrist_target = on_thigh;
      arm.elbow_hint = Vec3(s * 0.5, -1.0, -0.5);
      arm.ik_weight = Ramp(t, t1 - 0.4 * sit_time, t1);
    }
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.amplitude = seat;
  p.variant = lap ? "hands_in_lap" : "hands_on_thighs";
}

}  // namespace comand::synth
