#pragma once
// Internal to comand_synth: footsteps and the root path shared by the
// stepping actions (walk, run, turn in place).
//
// A foot is a list of Footsteps. During a step's stance the foot rolls
// heel → flat → toe: the ankle stays on its plant until heel-off, then the
// toe stays put while the heel rises, so neither the ankle nor the toe joint
// slides while it is flagged as a contact. Between two steps the foot swings
// along a smooth arc from the previous lift-off to the next plant.

#include <array>
#include <limits>
#include <vector>

#include "pipeline/core/synth/body.h"

namespace comand::synth {

constexpr double kNever = std::numeric_limits<double>::infinity();

// One stance of one foot.
struct Footstep {
  double t_down = -kNever;     // touchdown (s); −inf: planted from the start
  double t_flat = -kNever;     // foot flat: the toe joint reaches the floor
  double t_heel_off = kNever;  // heel starts rising, the toe stays put
  double t_up = kNever;        // lift-off (s); +inf: stays planted
  Vec3 ankle = Vec3::Zero();   // ankle while planted (m), toe on the floor
  double stance_pitch = -1.0;  // foot pitch while planted (rad); < 0: flat
                               // (FlatPitch); a runner stays on the ball
  double yaw = 0.0;            // foot heading while planted (rad)
  double pitch_down = 0.0;     // foot pitch at touchdown (rad, toe up < flat)
  double pitch_up = 0.0;       // foot pitch at lift-off (rad, toe down)
  double lift = 0.08;          // apex of the swing that lands here (m)
  double lift_peak = 0.4;      // where in that swing (0..1) the apex falls
  // Shares of that swing spent lifting straight up before the foot travels
  // and dropping straight down after it arrived (turning steps use both; a
  // walking foot leaves the floor already moving and only drops).
  double lift_frac = 0.12;
  double drop_frac = 0.12;
  // Horizontal rate at the start of that swing, as a share of its travel
  // per unit of swing time: a walking foot leaves the floor already moving
  // with the body, which keeps the knee from snapping straight at toe-off.
  double swing_start_rate = 0.0;
};

// Pitch of `step` while planted: stance_pitch, or FlatPitch(side).
double StancePitch(int side, const Footstep& step);
// Ankle of a foot planted with its toe joint on the floor at this pitch.
double PlantedAnkleHeight(int side, double pitch);

// The foot of `side` at time t (s) over its time-ordered `steps` (the first
// starting at −inf). Contacts: ankle planted, toe joint planted.
FootTarget EvalFoot(int side,
                    const std::vector<Footstep>& steps,
                    double t,
                    bool* ankle_contact,
                    bool* toe_contact);

// A root path on the floor: position (x, z) and heading, integrated from a
// speed and turn-rate profile at a fine step and interpolated linearly.
class RootPath {
 public:
  // speed(t) in m/s and turn_rate(t) in rad/s on [t_begin, t_end]; starts at
  // `start` with heading `yaw0`.
  template <typename SpeedFn, typename TurnFn>
  RootPath(double t_begin,
           double t_end,
           const Vec3& start,
           double yaw0,
           const SpeedFn& speed,
           const TurnFn& turn_rate)
      : t_begin_(t_begin) {
    const int n = static_cast<int>((t_end - t_begin) / kStep) + 2;
    pos_.resize(n);
    yaw_.resize(n);
    pos_[0] = start;
    yaw_[0] = yaw0;
    for (int i = 1; i < n; ++i) {
      const double t = t_begin + (i - 0.5) * kStep;  // midpoint rule
      const double yaw_mid = yaw_[i - 1] + 0.5 * kStep * turn_rate(t);
      pos_[i] = pos_[i - 1] + kStep * speed(t) * Forward(yaw_mid);
      yaw_[i] = yaw_[i - 1] + kStep * turn_rate(t);
    }
  }
  Vec3 Position(double t) const;  // (x, 0, z), clamped to the sampled range
  double Yaw(double t) const;

 private:
  static constexpr double kStep = kDt / 8.0;
  double t_begin_;
  std::vector<Vec3> pos_;
  std::vector<double> yaw_;
};

// Frames of a stepping action: evaluates both feet for every frame, fills
// `frames[t].foot` and the contact flags [l ankle, l toe, r ankle, r toe].
void ApplyFootsteps(const std::array<std::vector<Footstep>, 2>& steps,
                    std::vector<BodyTargets>* frames,
                    std::vector<std::array<bool, 4>>* contacts);

}  // namespace comand::synth
