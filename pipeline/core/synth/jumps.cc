// Jumps and jumping jacks: the two actions with a flight phase. The pelvis
// follows a countermovement (crouch, push, ballistic flight, landing), the
// heels roll up before the toes leave the floor and come down after they
// land, and the toes stay put whenever they are on the floor.

#include <algorithm>
#include <cmath>

#include "pipeline/core/synth/actions.h"

namespace comand::synth {
namespace {

// Height of the pelvis at which legs with the knees bent by `knee` and the
// heels raised to `pitch` just reach the toes on the floor (feet
// `half_width` out).
double TakeoffHeight(double half_width,
                     double pitch,
                     double knee = 15.0 * kDeg) {
  const double ankle_y = FootLength(kLeft) * std::sin(pitch);
  return StandingRootHeight(half_width, knee, 0.0, ankle_y);
}

}  // namespace

// long-function-ok: a keyframe table (crouch, push, flight, landing,
// recovery) evaluated per frame; its random draws fix the data.
void BuildJump(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  const double rise = rng->Uniform(0.06, 0.16) * style.energy;  // flight apex
  const double v0 = std::sqrt(2.0 * kGravity * rise);
  const double flight = 2.0 * v0 / kGravity;
  const double crouch_t = rng->Uniform(0.4, 0.65),
               push_t = rng->Uniform(0.32, 0.4);
  const double land_t = rng->Uniform(0.35, 0.5),
               recover_t = rng->Uniform(0.35, 0.6);
  const double gap = rng->Uniform(0.2, 0.8);
  const double depth = rng->Uniform(0.12, 0.22),
               land_depth = depth * rng->Uniform(0.6, 0.9);
  const bool forward = rng->Chance(0.5);
  const double distance = forward ? rng->Uniform(0.2, 0.6) : 0.0;
  const double tuck = rng->Uniform(0.0, 0.06);
  const double pitch_max = rng->Uniform(0.8, 1.0);
  double t0 = rng->Uniform(0.1, 1.0);
  const double length = crouch_t + push_t + flight + land_t + recover_t;
  // Short clips start the jump at once and may end during the recovery
  // (never squeezed: a faster jump would turn the joints too fast per frame).
  if (t0 + length + 0.1 > ctx.Duration()) t0 = 0.1;
  const int max_reps = std::max(
      1, static_cast<int>((ctx.Duration() - t0 + gap - 0.1) / (length + gap)));
  const int reps = rng->Int(1, std::min(3, max_reps));
  const double arm_back = rng->Uniform(0.2, 0.4),
               arm_up = rng->Uniform(0.7, 1.1);

  FillStanding(ctx, clip);
  const BodyTargets stand = StandingPose(style);
  const double y_stand = stand.root.y();
  // Take off and land with the knees still a little bent: a landing on
  // straight legs would fold them within a frame.
  // The pelvis starts travelling forward late in the push; at take-off it
  // leads the ankles by `lead`, which the take-off height allows for.
  const double travel_start = crouch_t + 0.6 * push_t;
  const double travel_time = push_t + flight + 0.5 * land_t - 0.6 * push_t;
  const double lead = distance * Smoother(0.4 * push_t / travel_time);
  const double ankle_z =
      ToeFromAnkle(kLeft, stand.foot[kLeft].ankle, 0.0, FlatPitch(kLeft)).z() -
      FootLength(kLeft) * std::cos(pitch_max);
  const double y_off =
      StandingRootHeight(style.half_width,
                         25.0 * kDeg,
                         ankle_z - lead,
                         FootLength(kLeft) * std::sin(pitch_max));
  KeyTrack arms(0.0);
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    // Which jump, and where in it.
    const int r = std::min(
        reps - 1, std::max(0, static_cast<int>((t - t0) / (length + gap))));
    const double k = t - t0 - r * (length + gap);  // time into jump r
    const double a = crouch_t, p = a + push_t, fl = p + flight, l = fl + land_t;
    double y = y_stand;
    bool airborne = false, rolling = false;
    if (k < 0.0 || k >= length) {
      y = y_stand;
    } else if (k < a) {
      y = Hermite(y_stand, 0.0, y_stand - depth, 0.0, a, k);
    } else if (k < p) {
      y = Hermite(y_stand - depth, 0.0, y_off, v0, push_t, k - a);
      rolling = true;
    } else if (k < fl) {
      const double tau = k - p;
      y = y_off + v0 * tau - 0.5 * kGravity * tau * tau;
      airborne = true;
    } else if (k < l) {
      y = Hermite(y_off, -v0, y_stand - land_depth, 0.0, land_t, k - fl);
      rolling = true;
    } else {
      y = Hermite(y_stand - land_depth, 0.0, y_stand, 0.0, recover_t, k - l);
    }
    const double bend = Clamp01((y_stand - y) / depth);
    // Forward travel: jump r goes from r·distance to (r + 1)·distance.
    const double done =
        k < 0.0 ? 0.0 : Smoother((k - travel_start) / travel_time);
    const double travel = distance * (r + (k >= length ? 1.0 : done));
    b.root.y() = y;
    b.root.z() += travel - 0.06 * bend;
    b.pitch = 0.15 * bend;
    b.spine_pitch = style.lean + 0.3 * bend;
    b.head_pitch = style.head_pitch - 0.5 * bend;
    // Heels: up over the second half of the push, down over most of the
    // landing (by time: the pelvis drops fast on landing).
    double heel = airborne ? 1.0 : 0.0;
    if (rolling) {
      heel = k < p ? Smooth((k - a - 0.4 * push_t) / (0.6 * push_t))
                   : 1.0 - Smooth((k - fl) / (0.7 * land_t));
    }
    for (int side : {kLeft, kRight}) {
      FootTarget& foot = b.foot[side];
      const double flat = FlatPitch(side);
      // The toes travel only while airborne (planted, they stay put), in
      // step with the pelvis so the legs stay under the body.
      const double done_off = Smoother((p - travel_start) / travel_time);
      const double done_land = Smoother((fl - travel_start) / travel_time);
      const double toe_done =
          k < p     ? 0.0
          : k >= fl ? 1.0
                    : Clamp01((done - done_off) / (done_land - done_off));
      Vec3 toe = ToeFromAnkle(side, stand.foot[side].ankle, foot.yaw, flat);
      // They land under the pelvis (its travel at landing); the pelvis
      // then carries on a little over them as it absorbs the landing.
      const double from = r == 0 ? 0.0 : r - 1.0 + done_land,
                   to = r + done_land;
      toe.z() += distance * (k >= length ? to : Lerp(from, to, toe_done));
      if (airborne)
        toe.y() = (y - y_off) + tuck * std::sin(kPi * (k - p) / flight);
      foot.pitch = Lerp(flat, pitch_max, heel);
      foot.ankle = AnkleFromToe(side, toe, foot.yaw, foot.pitch);
      clip->contacts[f][2 * side] = heel <= 0.0;
      clip->contacts[f][2 * side + 1] = !airborne;
    }
    // Arms: back in the crouch, forward and up at take-off, down on landing.
    double swing = 0.0;
    if (k >= 0.0 && k < length) {
      KeyTrack track(0.0, /*flowing=*/true);
      track.Add(0.0, 0.0)
          .Add(0.5 * a, -arm_back)
          .Add(0.5 * (fl + l), arm_up)
          .Add(length, 0.0);
      swing = track(k);
    }
    for (int side : {kLeft, kRight}) {
      b.arm[side].upper_dir =
          ArmDirection(side, swing, style.arm_abduction + 0.1 * bend);
      b.arm[side].elbow_flex = style.elbow_flex + 0.2 * std::max(0.0, swing);
      b.arm[side].elevation = 0.1 * std::max(0.0, swing - 1.5);
    }
  }
  SynthParameters& prm = clip->params;
  prm.start_delay_s = t0;
  prm.repetitions = reps;
  prm.amplitude = rise;
  prm.distance_m = distance;
  prm.variant = forward ? "forward" : "in_place";
}

void BuildJumpingJack(const ActionContext& ctx, Rng* rng, ActionClip* clip) {
  const Style& style = ctx.style;
  const double period = rng->Uniform(1.0, 1.4);  // out and back in
  const double half = 0.5 * period;
  const double contact =
      rng->Uniform(0.45, 0.6);  // share of a half on the floor
  const double hop = rng->Uniform(0.04, 0.1);
  const double dip = rng->Uniform(0.03, 0.07);
  const double ball = rng->Uniform(0.55, 0.8);  // heel raise while hopping
  const double w_in = style.half_width, w_out = rng->Uniform(0.28, 0.4);
  const double arm_up = rng->Uniform(2.3, 2.7),
               arm_forward = rng->Uniform(0.15, 0.35);
  const double elbow = rng->Uniform(0.1, 0.3);
  double t0 = rng->Uniform(0.3, 1.0);
  t0 = std::min(t0, std::max(0.3, ctx.Duration() - period - 0.6));
  const int cycles =
      std::max(1, static_cast<int>((ctx.Duration() - t0 - 0.5) / period));
  const double t_end = t0 + cycles * period;

  FillStanding(ctx, clip);
  const BodyTargets stand = StandingPose(style);
  for (int f = 0; f < ctx.num_frames; ++f) {
    const double t = f * kDt;
    BodyTargets& b = clip->frames[f];
    // Half k: on the floor, then a hop that moves the feet out (k even) or
    // in (k odd); the arms travel over the whole half.
    const double heels =
        Ramp(t, t0 - 0.3, t0) * (1.0 - Ramp(t, t_end, t_end + 0.3));
    double width = w_in, open = 0.0, lift = 0.0, sink = 0.0;
    bool airborne = false;
    if (t >= t0 && t < t_end) {
      const int k = static_cast<int>((t - t0) / half);
      const double u = (t - t0 - k * half) / half;
      const double from = k % 2 == 0 ? w_in : w_out,
                   to = k % 2 == 0 ? w_out : w_in;
      if (u < contact) {
        width = from;
        sink = dip * std::sin(kPi * u / contact);
      } else {
        const double tau = (u - contact) / (1.0 - contact);
        width = Lerp(from, to, Smoother((tau - 0.2) / 0.6));  // up first
        lift = hop * std::sin(kPi * tau);
        airborne = true;
      }
      open = k % 2 == 0 ? Smooth(u) : 1.0 - Smooth(u);
    }
    const double pitch_ball = Lerp(FlatPitch(kLeft), ball, heels);
    const double base = TakeoffHeight(width, pitch_ball) - 0.015;
    b.root.y() = Lerp(stand.root.y(), base, heels) + lift - sink;
    b.root.x() = Lerp(b.root.x(), 0.0, heels);
    for (int side : {kLeft, kRight}) {
      const double s = SideSign(side);
      FootTarget& foot = b.foot[side];
      const double flat = FlatPitch(side);
      foot.yaw = s * (style.toe_out + 0.3 * (width - w_in) / (w_out - w_in));
      foot.pitch = Lerp(flat, ball, heels);
      const Vec3 ankle_flat(
          s * width, kAnkleHeight, stand.foot[side].ankle.z());
      Vec3 toe =
          ToeFromAnkle(side, ankle_flat, foot.yaw, flat);  // on the floor
      toe.y() = lift;
      foot.ankle = AnkleFromToe(side, toe, foot.yaw, foot.pitch);
      clip->contacts[f][2 * side] = heels <= 0.0;
      clip->contacts[f][2 * side + 1] = !airborne;
      ArmTarget& arm = b.arm[side];
      const double abduction = Lerp(style.arm_abduction, arm_up, open);
      arm.upper_dir =
          Vec3(s * std::sin(abduction), -std::cos(abduction), arm_forward)
              .normalized();
      arm.bend_dir = Vec3::UnitZ();
      arm.elbow_flex = elbow;
      arm.elevation = 0.2 * open;
    }
  }
  SynthParameters& p = clip->params;
  p.start_delay_s = t0;
  p.repetitions = cycles;
  p.cycle_frequency_hz = 1.0 / period;
  p.amplitude = hop;
}

}  // namespace comand::synth
