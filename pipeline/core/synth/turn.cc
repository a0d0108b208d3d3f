// Turn in place: the heading changes by 90–180° in a few small steps. Each
// step lifts one foot, turns it and puts it down around the same centre, so
// the feet never slide while planted; the head and chest lead the pelvis.

#include <algorithm>
#include <cmath>

#include "pipeline/core/synth/actions.h"
#include "pipeline/core/synth/gait.h"

namespace comand::synth {

// long-function-ok: a keyframe table (steps, headings, lifts) whose random
// draws are interleaved with its keys; the draw order fixes the data.
void BuildTurnInPlace(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  // Steps of 35–50° (at most 50° in short clips), 0.5–0.75 s apart, plus
  // one that closes the stance; a short clip turns less (never under 90°).
  constexpr double kMinSpacing = 0.5;
  const int fit =
      std::max(3, static_cast<int>((ctx.Duration() - 0.65) / kMinSpacing));
  const int num_main_fit = fit - 1;
  double angle = rng->Uniform(90.0, 180.0);
  angle = std::min(angle, std::max(90.0, 50.0 * num_main_fit));
  const int num_main = std::min(
      num_main_fit,
      std::max(2,
               static_cast<int>(std::ceil(angle / rng->Uniform(35.0, 50.0)))));
  angle *= kDeg * rng->Sign();
  const int num_steps = num_main + 1;  // the last one closes the stance
  double spacing = rng->Uniform(0.55, 0.75);
  spacing = std::max(kMinSpacing,
                     std::min(spacing, (ctx.Duration() - 0.65) / num_steps));
  const double swing = spacing * rng->Uniform(0.7, 0.8);
  const double turn_time = num_steps * spacing;
  const double t0 = rng->Uniform(
      0.2, std::max(0.25, std::min(2.0, ctx.Duration() - turn_time - 0.4)));
  const int lead = angle > 0.0 ? kLeft : kRight;  // step towards the turn
  const double lift = rng->Uniform(0.04, 0.07);

  std::array<std::vector<Footstep>, 2> steps;
  for (int side : {kLeft, kRight}) {
    Footstep stand;
    stand.ankle = Vec3(SideSign(side) * style.half_width, kAnkleHeight, -0.02);
    stand.yaw = SideSign(side) * style.toe_out;
    steps[side].push_back(stand);
  }
  for (int k = 0; k < num_steps; ++k) {
    const int side = k % 2 == 0 ? lead : 1 - lead;
    const double heading = k < num_main ? angle * (k + 1) / num_main : angle;
    const double t_lift = t0 + k * spacing;
    // The previous plant of this foot lifts now.
    Footstep& previous = steps[side].back();
    previous.t_up = t_lift;
    previous.t_heel_off = std::max(previous.t_flat, t_lift - 0.2);
    previous.pitch_up = FlatPitch(side) + 0.25;
    Footstep step;
    step.t_down = t_lift + swing;
    step.t_flat = step.t_down + 0.05;
    step.ankle = RotY(heading) *
                 Vec3(SideSign(side) * style.half_width, kAnkleHeight, -0.02);
    step.yaw = heading + SideSign(side) * style.toe_out;
    step.pitch_down = FlatPitch(side) - 0.1;
    step.lift = lift;
    step.lift_peak = 0.5;
    step.lift_frac = 0.12;
    step.drop_frac = 0.12;
    steps[side].push_back(step);
  }

  const double t_end_turn = t0 + (num_steps - 1) * spacing + swing;
  clip->frames.assign(ctx.num_frames, StandingPose(style));
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    const double yaw = angle * Ramp(t, t0 - 0.15, t_end_turn);
    const double lead_yaw = angle * Ramp(t, t0 - 0.45, t_end_turn - 0.4);
    b.yaw = yaw;
    b.spine_yaw = 0.4 * (lead_yaw - yaw);
    b.head_yaw = 0.6 * (lead_yaw - yaw);
    // Weight over the standing foot while the other one swings.
    Vec3 shift = Vec3::Zero();
    for (int k = 0; k < num_steps; ++k) {
      const int side = k % 2 == 0 ? lead : 1 - lead;
      const double t_lift = t0 + k * spacing;
      shift -= SideSign(side) * 0.025 *
               Bump(t, t_lift - 0.15, t_lift + swing + 0.1) * LeftOf(yaw);
    }
    b.root = RotY(yaw) * Vec3(0.0, b.root.y(), 0.0) + shift;
    b.root.y() = StandingRootHeight(style.half_width, style.knee_flex, -0.02) -
                 0.02 * Ramp(t, t0 - 0.3, t0) *
                     (1.0 - Ramp(t, t_end_turn, t_end_turn + 0.3));
    for (int side : {kLeft, kRight}) {
      const double swing_arm =
          0.1 * std::sin(2.0 * kPi * (t - t0) / (2.0 * spacing)) *
          SideSign(side) * (angle > 0 ? 1.0 : -1.0);
      b.arm[side].upper_dir =
          ArmDirection(side,
                       0.05 + swing_arm * Bump(t, t0 - 0.2, t_end_turn + 0.2),
                       style.arm_abduction);
    }
    AddIdleMotion(t, style, 1.0, &b);
  }
  ApplyFootsteps(steps, &clip->frames, &clip->contacts);
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.turn_angle_deg = angle / kDeg;
  p.repetitions = num_steps;
  p.variant = angle > 0.0 ? "left" : "right";
}

}  // namespace comand::synth
