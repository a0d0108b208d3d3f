// Kicks, punches and waves: standing actions whose feet stay planted except
// the kicking foot. The kick is chamber → snap → retract with the weight
// shifted over the support foot; punches reach the wrist to a point ahead
// of the shoulder with a trunk twist; a wave raises the arm and swings the
// forearm side to side.

#include <algorithm>
#include <cmath>

#include "pipeline/core/synth/actions.h"

namespace comand::synth {
namespace {

// How many repetitions of `length` seconds, `gap` apart, fit after t0 with
// `tail` seconds left at the end (at least one).
int FitRepetitions(
    double duration, double t0, double length, double gap, double tail) {
  return std::max(
      1, static_cast<int>((duration - t0 - tail + gap) / (length + gap)));
}

}  // namespace

// long-function-ok: a keyframe table (chamber, snap, retract per kick) whose
// random draws are interleaved with its keys; the draw order fixes the data.
void BuildKick(int side, const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  const double s = SideSign(side);
  const int support = 1 - side;
  double length = rng->Uniform(1.5, 1.9);
  const double gap = rng->Uniform(0.2, 0.8);
  double t0 = rng->Uniform(0.2, 1.0);
  if (t0 + length + 0.3 > ctx.Duration())
    t0 = std::max(0.1, ctx.Duration() - length - 0.3);
  length = std::min(length, ctx.Duration() - t0 - 0.2);
  const int reps = rng->Int(
      1, std::min(3, FitRepetitions(ctx.Duration(), t0, length, gap, 0.3)));
  const bool guard = rng->Chance(0.35);
  const double angle =  // of the extended leg, from vertical
      std::min(72.0, rng->Uniform(50.0, 66.0) * style.energy) * kDeg;
  const double lean_back = rng->Uniform(0.1, 0.3);

  FillStanding(ctx, clip);
  const BodyTargets stand = StandingPose(style);
  const Vec3 plant = stand.foot[side].ankle;
  const double flat = FlatPitch(side);
  const double hip_y = stand.root.y();
  const double reach = 0.96 * LegReach(side, 0.0);
  const Vec3 hip(s * HipWidth(side), hip_y, 0.0);
  // Ankle keys per kick: plant → chamber → extended → chamber → plant.
  const Vec3 chamber(s * 0.9 * HipWidth(side),
                     hip_y - rng->Uniform(0.45, 0.52),
                     rng->Uniform(0.1, 0.2));
  const Vec3 extended =
      hip + reach * Vec3(0.0, -std::cos(angle), std::sin(angle));
  const double kick_pitch = rng->Uniform(0.35, 0.7);
  KeyTrack x(plant.x(), true), y(plant.y(), true), z(plant.z(), true),
      pitch(flat, true);
  KeyTrack shift(0.0), dip(0.0), lean(0.0), arms(0.0), yaw(s * style.toe_out);
  std::vector<std::pair<double, double>> airborne;
  for (int r = 0; r < reps; ++r) {
    const double k = t0 + r * (length + gap);
    // The foot rises before it travels and travels before it comes down.
    auto key = [&](double frac, const Vec3& p, double pt, double lead = 0.0) {
      x.Add(k + (frac + lead) * length, p.x());
      y.Add(k + frac * length, p.y());
      z.Add(k + (frac + lead) * length, p.z());
      pitch.Add(k + frac * length, pt);
    };
    key(0.18, plant, flat, 0.04);
    key(0.35, chamber, 0.6);
    key(0.57, extended, kick_pitch);
    key(0.61, extended, kick_pitch);
    key(0.76, chamber, 0.6);
    key(0.94, plant, flat, -0.04);
    yaw.Add(k + 0.18 * length, s * style.toe_out)
        .Add(k + 0.35 * length, 0.0)
        .Add(k + 0.76 * length, 0.0)
        .Add(k + 0.94 * length, s * style.toe_out);
    airborne.emplace_back(k + 0.18 * length, k + 0.94 * length);
    shift.Add(k, 0.0)
        .Add(k + 0.2 * length, 1.0)
        .Add(k + 0.85 * length, 1.0)
        .Add(k + length, 0.0);
    dip.Add(k + 0.15 * length, 0.0)
        .Add(k + 0.4 * length, 1.0)
        .Add(k + 0.7 * length, 1.0)
        .Add(k + 0.9 * length, 0.0);
    lean.Add(k + 0.35 * length, 0.0)
        .Add(k + 0.56 * length, 1.0)
        .Add(k + 0.62 * length, 1.0)
        .Add(k + 0.82 * length, 0.0);
    if (!guard) {
      arms.Add(k + 0.1 * length, 0.0)
          .Add(k + 0.4 * length, 1.0)
          .Add(k + 0.75 * length, 1.0)
          .Add(k + 0.95 * length, 0.0);
    }
  }
  if (guard) {  // up before the first kick, down after the last
    const double last = t0 + (reps - 1) * (length + gap);
    arms.Add(std::max(0.0, t0 - 0.3), 0.0)
        .Add(t0 + 0.2 * length, 1.0)
        .Add(last + 0.85 * length, 1.0)
        .Add(last + 0.85 * length + 0.6, 0.0);
  }
  const double support_x = stand.foot[support].ankle.x();
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    b.root.x() += 0.8 * support_x * shift(t);
    b.root.y() -= 0.03 * dip(t);
    b.root.z() += 0.03 * lean(t);
    b.pitch = -0.5 * lean_back * lean(t);
    b.spine_pitch = style.lean - 0.5 * lean_back * lean(t);
    b.roll = s * 0.06 * dip(t);
    FootTarget& foot = b.foot[side];
    foot.ankle = Vec3(x(t), y(t), z(t));
    foot.pitch = pitch(t);
    foot.yaw = yaw(t);
    const double toe_y =
        ToeFromAnkle(side, foot.ankle, foot.yaw, foot.pitch).y();
    if (toe_y < 0.0) foot.ankle.y() -= toe_y;
    for (const auto& [up, down] : airborne) {
      if (t > up && t < down) {
        clip->contacts[f][2 * side] = false;
        clip->contacts[f][2 * side + 1] = false;
      }
    }
    // Arms: a fighting guard, or a counter-swing (kick side back).
    for (int arm_side : {kLeft, kRight}) {
      ArmTarget target;
      if (guard) {
        target = ArmFromDirections(ArmDirection(arm_side, 0.5, 0.25),
                                   Vec3(-SideSign(arm_side) * 0.3, 1.0, 0.6));
      } else {
        const double swing = arm_side == side ? -0.35 : 0.45;
        target = b.arm[arm_side];
        target.upper_dir = ArmDirection(arm_side, swing, 0.35);
        target.elbow_flex = 0.6;
      }
      b.arm[arm_side] = BlendArms(b.arm[arm_side], target, arms(t));
    }
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.repetitions = reps;
  p.amplitude = extended.y();
  p.variant = guard ? "guard" : "counter_swing";
}

void BuildPunch(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  const int lead = rng->Chance(0.5) ? kLeft : kRight;
  const double ls = SideSign(lead);
  // Fighting stance: lead foot forward, body turned to show the lead side.
  const double turn = -ls * rng->Uniform(0.25, 0.5);
  const double forward = rng->Uniform(0.15, 0.25),
               back = rng->Uniform(0.1, 0.18);
  const double width = rng->Uniform(0.1, 0.16);
  const double crouch = rng->Uniform(0.02, 0.07);
  const double bounce_freq = rng->Uniform(1.5, 2.5);
  const double bounce = rng->Chance(0.5) ? rng->Uniform(0.005, 0.015) : 0.0;
  FillStanding(ctx, clip);
  // The punches: alternate hands, starting with the lead.
  const double t0 = rng->Uniform(0.3, 0.8);
  const double interval = rng->Uniform(0.5, 0.9);
  const double extend = rng->Uniform(0.28, 0.34),
               retract = rng->Uniform(0.3, 0.36);
  std::array<KeyTrack, 2> reach = {KeyTrack(0.0), KeyTrack(0.0)};
  int count = 0;
  for (double t = t0; t + extend + retract < ctx.Duration() - 0.2;
       t += interval) {
    const int hand = count % 2 == 0 ? lead : 1 - lead;
    reach[hand].Add(t, 0.0).Add(t + extend, 1.0).Add(t + extend + retract, 0.0);
    ++count;
  }
  const double height = rng->Uniform(0.4, 0.5);  // punch height above pelvis
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    b.yaw = turn;
    b.root.y() -= crouch - bounce * std::sin(2.0 * kPi * bounce_freq * t);
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      const double along = side == lead ? forward : -back;
      b.foot[side].ankle = RotY(turn) * Vec3(s * width, kAnkleHeight, along);
      b.foot[side].yaw = turn + s * style.toe_out + 0.3 * ls;
    }
    b.spine_yaw = 0.0;
    for (int side : {kLeft, kRight})
      b.spine_yaw += -SideSign(side) * 0.35 * reach[side](t);
    b.spine_yaw -= 0.5 * turn;  // chest faces the target more than the hips
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      const double e = reach[side](t);
      ArmTarget& arm = b.arm[side];
      // Fists in front of the chin, forearms slanting forward.
      const Vec3 guard(s * 0.1, 0.44, 0.34);
      // Straight ahead of the shoulder, just short of full reach.
      const Vec3 shoulder(s * 0.24, 0.41, 0.02);
      const Vec3 hit =
          shoulder + 0.94 * (UpperArmLength(side) + ForearmLength(side)) *
                         Vec3(-s * 0.2, height - 0.45, 1.0).normalized();
      arm.wrist_target = TrunkPoint(b, guard + e * (hit - guard));
      arm.elbow_hint = Vec3(s * 0.6, -1.0, -0.3);
      arm.ik_weight = 1.0;
      arm.protraction = 0.2 * e;
    }
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.repetitions = count;
  p.cycle_frequency_hz = 1.0 / interval;
  p.variant = lead == kLeft ? "lead_left" : "lead_right";
}

void BuildWave(int side, const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const double s = SideSign(side);
  const double raise = rng->Uniform(0.7, 1.1), lower = rng->Uniform(0.7, 1.1);
  const double freq = rng->Uniform(0.9, 1.5);
  const double amp = rng->Uniform(0.18, 0.3);
  double t_raise = rng->Uniform(0.2, 1.2);
  t_raise = std::min(t_raise,
                     std::max(0.1, ctx.Duration() - raise - 1.5 / freq - 0.2));
  const bool keep_up = rng->Chance(0.4);  // still waving when the clip ends
  const double t_wave = t_raise + raise;
  double t_lower = ctx.Duration() - lower - rng->Uniform(0.0, 1.0);
  if (keep_up || t_lower < t_wave + 1.5 / freq) t_lower = ctx.Duration() + 1.0;
  const double abduction = rng->Uniform(70.0, 115.0) * kDeg;
  const double front = rng->Uniform(0.0, 40.0) * kDeg;
  const double tilt = rng->Uniform(0.0, 0.2);
  const double forearm_forward = rng->Uniform(0.45, 0.7);
  FillStanding(ctx, clip);
  const Vec3 upper = RotY(-s * front) * ArmDirection(side, 0.0, abduction);
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    const double up =
        Ramp(t, t_raise, t_wave) * (1.0 - Ramp(t, t_lower, t_lower + lower));
    const double osc = amp * Ramp(t, t_wave - 0.2 * raise, t_wave + 0.3) *
                       (1.0 - Ramp(t, t_lower - 0.3, t_lower + 0.1)) *
                       std::sin(2.0 * kPi * freq * (t - t_wave));
    const double beta = tilt + osc;
    // The forearm leans forward as well: straight up it would sit at the
    // antiparallel of its rest direction, where the 6D features flip.
    const Vec3 fore(s * std::sin(beta), std::cos(beta), forearm_forward);
    ArmTarget wave = ArmFromDirections(upper, fore);
    wave.elevation = 0.12;
    b.arm[side] = BlendArms(b.arm[side], wave, up);
    b.spine_roll += s * 0.04 * up;  // lean a little away from the raised arm
    b.head_yaw += s * 0.1 * up;
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t_raise;
  p.cycle_frequency_hz = freq;
  p.amplitude = amp;
  p.variant = front > 25.0 * kDeg ? "front" : "side";
}

}  // namespace comand::synth
