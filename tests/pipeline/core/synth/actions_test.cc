// Each action does what its label says: checks on the joint positions of a
// few clips per action (start at the origin facing +Z, so axes are fixed).

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "pipeline/core/synth/synth.h"

namespace comand::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

Eigen::Vector3d Joint(const SynthMotion& m, int t, int j) {
  return m.joints.row(t).segment<3>(3 * j).transpose();
}

// Clips of one action, placed at the origin facing +Z.
std::vector<SynthMotion> Clips(Action action, int count = 5) {
  SynthOptions options;
  options.random_placement = false;
  std::vector<SynthMotion> clips;
  for (int i = 0; i < count; ++i)
    clips.push_back(GenerateOne(action, 300 + i, options));
  return clips;
}

bool AllOff(const SynthMotion& m, int t) {
  return m.contacts.row(t).sum() == 0;
}

// Heading (rad) of the hips at frame t: ψ = atan2(f_x, f_z) with f = up × (l −
// r).
double Heading(const SynthMotion& m, int t) {
  const Eigen::Vector3d across = Joint(m, t, 1) - Joint(m, t, 2);
  return std::atan2(across.z(), across.x()) * -1.0;
}

TEST(Walk, AlwaysHasAFootDown) {
  for (const SynthMotion& m : Clips(Action::kWalk)) {
    for (int t = 0; t < m.num_frames(); ++t)
      EXPECT_FALSE(AllOff(m, t)) << m.name << " " << t;
  }
}

TEST(Run, HasFlightPhases) {
  for (const SynthMotion& m : Clips(Action::kRun)) {
    int flight = 0;
    for (int t = 0; t < m.num_frames(); ++t) flight += AllOff(m, t) ? 1 : 0;
    EXPECT_GT(flight, m.num_frames() / 10) << m.name;
    const double travelled =
        (Joint(m, m.num_frames() - 1, 0) - Joint(m, 0, 0)).norm();
    EXPECT_GT(travelled / (m.num_frames() / 20.0), 1.5) << m.name;  // m/s
  }
}

TEST(Jump, PelvisRisesInFlight) {
  for (const SynthMotion& m : Clips(Action::kJump)) {
    const double stand = Joint(m, 0, 0).y();
    double highest_airborne = 0.0;
    for (int t = 0; t < m.num_frames(); ++t) {
      if (AllOff(m, t))
        highest_airborne = std::max(highest_airborne, Joint(m, t, 0).y());
    }
    EXPECT_GT(highest_airborne, stand + 0.05) << m.name;
  }
}

TEST(JumpingJack, SpreadsArmsAndLegs) {
  for (const SynthMotion& m : Clips(Action::kJumpingJack)) {
    double spread = 0.0, wrists_over_head = -1.0;
    for (int t = 0; t < m.num_frames(); ++t) {
      spread =
          std::max(spread, std::abs(Joint(m, t, 7).x() - Joint(m, t, 8).x()));
      wrists_over_head =
          std::max(wrists_over_head,
                   std::min(Joint(m, t, 20).y(), Joint(m, t, 21).y()) -
                       Joint(m, t, 15).y());
    }
    EXPECT_GT(spread, 0.45) << m.name;
    EXPECT_GT(wrists_over_head, 0.0) << m.name;
  }
}

TEST(SitDown, StaysSeated) {
  for (const SynthMotion& m : Clips(Action::kSitDown)) {
    const double last = Joint(m, m.num_frames() - 1, 0).y();
    EXPECT_LT(last, Joint(m, 0, 0).y() - 0.3) << m.name;
    EXPECT_NEAR(last, m.parameters.amplitude, 0.03) << m.name;
    for (int t = 0; t < m.num_frames(); ++t)
      EXPECT_EQ(m.contacts.row(t).sum(), 4) << m.name;
  }
}

TEST(Squat, LowersThePelvis) {
  for (const SynthMotion& m : Clips(Action::kSquat)) {
    double lowest = 1e9;
    for (int t = 0; t < m.num_frames(); ++t)
      lowest = std::min(lowest, Joint(m, t, 0).y());
    EXPECT_LT(lowest, Joint(m, 0, 0).y() - 0.2) << m.name;
  }
}

TEST(TurnInPlace, TurnsByTheRecordedAngle) {
  for (const SynthMotion& m : Clips(Action::kTurnInPlace)) {
    const int last = m.num_frames() - 1;
    const double turned = Heading(m, last) - Heading(m, 0);
    const double error = std::remainder(
        turned - m.parameters.turn_angle_deg * kRadPerDeg, 2.0 * kPi);
    EXPECT_LT(std::abs(error), 15.0 * kRadPerDeg) << m.name;
    const Eigen::Vector3d moved = Joint(m, last, 0) - Joint(m, 0, 0);
    EXPECT_LT(std::hypot(moved.x(), moved.z()), 0.2) << m.name;
  }
}

TEST(Kick, RaisesTheKickingFootOnly) {
  for (Action action : {Action::kKickLeft, Action::kKickRight}) {
    const int kick = action == Action::kKickLeft ? 7 : 8;
    const int support = action == Action::kKickLeft ? 2 : 0;  // contact column
    for (const SynthMotion& m : Clips(action)) {
      double high = 0.0;
      for (int t = 0; t < m.num_frames(); ++t) {
        high = std::max(high, Joint(m, t, kick).y());
        EXPECT_EQ(m.contacts(t, support), 1)
            << m.name << " support foot lifted at " << t;
      }
      EXPECT_GT(high, 0.3) << m.name;
    }
  }
}

TEST(Wave, RaisesOnlyTheWavingHand) {
  for (Action action : {Action::kWaveLeftHand, Action::kWaveRightHand}) {
    const int wave = action == Action::kWaveLeftHand ? 20 : 21;
    const int other = action == Action::kWaveLeftHand ? 21 : 20;
    for (const SynthMotion& m : Clips(action)) {
      double up = -1.0, other_up = -1.0;
      for (int t = 0; t < m.num_frames(); ++t) {
        up = std::max(up, Joint(m, t, wave).y() - Joint(m, t, wave - 4).y());
        other_up =
            std::max(other_up, Joint(m, t, other).y() - Joint(m, t, 9).y());
      }
      EXPECT_GT(up, 0.1) << m.name << ": waving hand well above its shoulder";
      EXPECT_LT(other_up, 0.0) << m.name << ": other hand below the chest";
    }
  }
}

TEST(Punch, ReachesForward) {
  for (const SynthMotion& m : Clips(Action::kPunch)) {
    double reach = 0.0;
    for (int t = 0; t < m.num_frames(); ++t) {
      for (int w : {20, 21})
        reach = std::max(reach, Joint(m, t, w).z() - Joint(m, t, 0).z());
    }
    EXPECT_GT(reach, 0.4) << m.name;
  }
}

}  // namespace
}  // namespace comand::synth
