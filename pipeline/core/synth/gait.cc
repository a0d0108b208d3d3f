#include "pipeline/core/synth/gait.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace comand::synth {
namespace {

// Stance of `step` at time t (t_down ≤ t ≤ t_up).
FootTarget Stance(int side,
                  const Footstep& step,
                  double t,
                  bool* ankle_contact,
                  bool* toe_contact) {
  const double flat = StancePitch(side, step);
  FootTarget foot;
  foot.yaw = step.yaw;
  foot.ankle = step.ankle;
  foot.pitch = flat;
  *ankle_contact = true;
  *toe_contact = true;
  if (t < step.t_flat) {  // heel rocker: the toe comes down to the floor
    const double s = Smooth((t - step.t_down) / (step.t_flat - step.t_down));
    foot.pitch = Lerp(step.pitch_down, flat, s);
    *toe_contact = false;
  } else if (t > step.t_heel_off) {  // toe rocker: the heel rises
    const double s =
        Smooth((t - step.t_heel_off) / (step.t_up - step.t_heel_off));
    foot.pitch = Lerp(flat, step.pitch_up, s);
    const Vec3 toe = ToeFromAnkle(side, step.ankle, step.yaw, flat);
    foot.ankle = AnkleFromToe(side, toe, step.yaw, foot.pitch);
    *ankle_contact = false;
  }
  return foot;
}

// Swing from lift-off of `from` to touchdown on `to`.
FootTarget Swing(int side, const Footstep& from, const Footstep& to, double t) {
  const double flat = StancePitch(side, from);
  const double u = Clamp01((t - from.t_up) / (to.t_down - from.t_up));
  const Vec3 toe_off = ToeFromAnkle(side, from.ankle, from.yaw, flat);
  const Vec3 start = AnkleFromToe(side, toe_off, from.yaw, from.pitch_up);
  const Vec3& end = to.ankle;
  FootTarget foot;
  const double travel_u =
      (u - to.lift_frac) / (1.0 - to.lift_frac - to.drop_frac);
  const double s =
      Hermite(0.0, to.swing_start_rate, 1.0, 0.0, 1.0, Clamp01(travel_u));
  foot.ankle = start + s * (end - start);
  // Height: a smooth blend from the lift-off height (heel up) to the landing
  // height plus a lift whose apex sits at lift_peak; the sine (not sine²)
  // leaves the floor at once, so the foot clears it fast.
  const double warp =
      u < to.lift_peak ? 0.5 * u / to.lift_peak
                       : 0.5 + 0.5 * (u - to.lift_peak) / (1.0 - to.lift_peak);
  foot.ankle.y() =
      Lerp(start.y(), end.y(), Smooth(u)) + to.lift * std::sin(kPi * warp);
  // The foot keeps its lift-off pitch while it rises and its landing pitch
  // while it drops, and turns in between.
  foot.pitch = Lerp(from.pitch_up, to.pitch_down, Smooth(travel_u));
  foot.yaw = Lerp(from.yaw, to.yaw, s);
  // Never let the toe dip below the floor on the way.
  const double toe_y = ToeFromAnkle(side, foot.ankle, foot.yaw, foot.pitch).y();
  if (toe_y < 0.0) foot.ankle.y() -= toe_y;
  return foot;
}

}  // namespace

double StancePitch(int side, const Footstep& step) {
  return step.stance_pitch < 0.0 ? FlatPitch(side) : step.stance_pitch;
}

double PlantedAnkleHeight(int side, double pitch) {
  return FootLength(side) * std::sin(pitch);
}

FootTarget EvalFoot(int side,
                    const std::vector<Footstep>& steps,
                    double t,
                    bool* ankle_contact,
                    bool* toe_contact) {
  CHECK(!steps.empty());
  CHECK(std::isinf(steps.front().t_down));
  size_t i = 0;
  while (i + 1 < steps.size() && t > steps[i].t_up) ++i;
  if (t >= steps[i].t_down || i == 0) {
    if (t <= steps[i].t_up)
      return Stance(side, steps[i], t, ankle_contact, toe_contact);
    // After the last lift-off: hold the last stance's end (should not
    // happen: builders plan steps past the end of the clip).
    return Stance(side, steps[i], steps[i].t_up, ankle_contact, toe_contact);
  }
  *ankle_contact = false;
  *toe_contact = false;
  return Swing(side, steps[i - 1], steps[i], t);
}

Vec3 RootPath::Position(double t) const {
  const double x = std::max(0.0, (t - t_begin_) / kStep);
  const size_t i = std::min(static_cast<size_t>(x), pos_.size() - 2);
  const double f = std::min(1.0, x - static_cast<double>(i));
  return pos_[i] + f * (pos_[i + 1] - pos_[i]);
}

double RootPath::Yaw(double t) const {
  const double x = std::max(0.0, (t - t_begin_) / kStep);
  const size_t i = std::min(static_cast<size_t>(x), yaw_.size() - 2);
  const double f = std::min(1.0, x - static_cast<double>(i));
  return Lerp(yaw_[i], yaw_[i + 1], f);
}

void ApplyFootsteps(const std::array<std::vector<Footstep>, 2>& steps,
                    std::vector<BodyTargets>* frames,
                    std::vector<std::array<bool, 4>>* contacts) {
  contacts->assign(frames->size(), {false, false, false, false});
  for (size_t f = 0; f < frames->size(); ++f) {
    const double t = static_cast<double>(f) * kDt;
    for (int side : {kLeft, kRight}) {
      bool ankle = false, toe = false;
      (*frames)[f].foot[side] = EvalFoot(side, steps[side], t, &ankle, &toe);
      (*contacts)[f][2 * side] = ankle;
      (*contacts)[f][2 * side + 1] = toe;
    }
  }
}

}  // namespace comand::synth
