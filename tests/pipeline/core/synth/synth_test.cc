#include "pipeline/core/synth/synth.h"

#include <cmath>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::synth {
namespace {

bool SameBits(const RowMatrixXd& a, const RowMatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::equal(a.data(), a.data() + a.size(), b.data());
}

TEST(GenerateOne, SameSeedGivesSameBits) {
  const SynthOptions options;
  for (Action action : AllActions()) {
    const SynthMotion a = GenerateOne(action, 42, options);
    const SynthMotion b = GenerateOne(action, 42, options);
    EXPECT_TRUE(SameBits(a.joints, b.joints)) << a.action_name;
    EXPECT_TRUE(SameBits(a.local_rotations, b.local_rotations))
        << a.action_name;
    ASSERT_EQ(a.captions.size(), b.captions.size());
    for (size_t i = 0; i < a.captions.size(); ++i)
      EXPECT_EQ(a.captions[i].text, b.captions[i].text);
  }
}

TEST(GenerateOne, DifferentSeedsDiffer) {
  const SynthOptions options;
  for (Action action : AllActions()) {
    const SynthMotion a = GenerateOne(action, 1, options);
    const SynthMotion b = GenerateOne(action, 2, options);
    EXPECT_FALSE(SameBits(a.joints, b.joints)) << a.action_name;
  }
}

TEST(GenerateSynthetic, SameBitsForOneAndTwoThreads) {
  SynthOptions options;
  options.num_motions = 24;
  options.seed = 7;
  options.threads = 1;
  const std::vector<SynthMotion> one = GenerateSynthetic(options);
  options.threads = 2;
  const std::vector<SynthMotion> two = GenerateSynthetic(options);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(SameBits(one[i].joints, two[i].joints)) << i;
    EXPECT_EQ(one[i].seed, 7u + i);
  }
}

TEST(GenerateSynthetic, RoundRobinCoversEveryAction) {
  SynthOptions options;
  options.num_motions = 2 * kNumActions;
  const std::vector<SynthMotion> motions = GenerateSynthetic(options);
  std::set<std::string> names;
  for (size_t i = 0; i < motions.size(); ++i) {
    EXPECT_EQ(motions[i].action_id, static_cast<int>(i % kNumActions));
    EXPECT_EQ(motions[i].action_name, ActionName(motions[i].action));
    names.insert(motions[i].action_name);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kNumActions));
}

TEST(GenerateSynthetic, HonoursActionSubset) {
  SynthOptions options;
  options.num_motions = 5;
  options.actions = {"squat", "punch"};
  const std::vector<SynthMotion> motions = GenerateSynthetic(options);
  ASSERT_EQ(motions.size(), 5u);
  for (size_t i = 0; i < motions.size(); ++i) {
    EXPECT_EQ(motions[i].action, i % 2 == 0 ? Action::kSquat : Action::kPunch);
  }
}

TEST(GenerateOne, LengthsWithinOptions) {
  SynthOptions options;
  for (uint64_t seed = 0; seed < 48; ++seed) {
    const SynthMotion m =
        GenerateOne(static_cast<Action>(seed % kNumActions), seed, options);
    EXPECT_GE(m.num_frames(), 40);
    EXPECT_LE(m.num_frames(), 200);
  }
  options.min_seconds = 3.0;
  options.max_seconds = 3.5;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    const SynthMotion m =
        GenerateOne(static_cast<Action>(seed % kNumActions), seed, options);
    EXPECT_GE(m.num_frames(), 60);
    EXPECT_LE(m.num_frames(), 70);
  }
}

TEST(GenerateOne, BoneLengthsExactEveryFrame) {
  for (Action action : AllActions()) {
    for (uint64_t seed = 0; seed < 3; ++seed) {
      const SynthMotion m = GenerateOne(action, seed, SynthOptions());
      for (int t = 0; t < m.num_frames(); ++t) {
        for (int j = 1; j < motion::kNumJoints; ++j) {
          const int p = motion::kParents[j];
          const double length = (m.joints.row(t).segment<3>(3 * j) -
                                 m.joints.row(t).segment<3>(3 * p))
                                    .norm();
          ASSERT_NEAR(length, motion::kTargetBoneLengths[j], 1e-6)
              << m.name << " frame " << t << " joint " << j;
        }
      }
    }
  }
}

TEST(GenerateOne, ExportedRotationsReproduceJoints) {
  // FK of root_translation + local_rotations (BVH convention) = joints.
  for (Action action : AllActions()) {
    const SynthMotion m = GenerateOne(action, 5, SynthOptions());
    ASSERT_EQ(m.local_rotations.cols(), 88);
    ASSERT_EQ(m.root_translation.rows(), m.num_frames());
    ASSERT_EQ(m.contacts.rows(), m.num_frames());
    for (int t = 0; t < m.num_frames(); t += 7) {
      std::array<Eigen::Matrix3d, motion::kNumJoints> world;
      std::array<Eigen::Vector3d, motion::kNumJoints> pos;
      for (int j = 0; j < motion::kNumJoints; ++j) {
        const Eigen::Vector4d q =
            m.local_rotations.row(t).segment<4>(4 * j).transpose();
        ASSERT_NEAR(q.norm(), 1.0, 1e-12);
        const Eigen::Matrix3d local =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
        const auto o = motion::TargetOffset(j);
        if (j == 0) {
          world[0] = local;
          pos[0] = m.root_translation.row(t).transpose();
        } else {
          const int p = motion::kParents[j];
          world[j] = world[p] * local;
          pos[j] = pos[p] + world[p] * Eigen::Vector3d(o[0], o[1], o[2]);
        }
        EXPECT_LT(
            (pos[j] - m.joints.row(t).segment<3>(3 * j).transpose()).norm(),
            1e-6)
            << m.name << " frame " << t << " joint " << j;
      }
    }
  }
}

TEST(GenerateOne, KneesAndElbowsBendTheRightWay) {
  // Knee rotations are hinges about local +X with flexion ≥ 0 (the shin
  // swings back); elbows are hinges about local −X (the forearm comes
  // forward). A negative angle would be a hyperextended joint.
  for (Action action : AllActions()) {
    for (uint64_t seed = 0; seed < 4; ++seed) {
      const SynthMotion m = GenerateOne(action, seed, SynthOptions());
      for (int t = 0; t < m.num_frames(); ++t) {
        for (int j : {4, 5, 18, 19}) {
          const Eigen::Vector4d q =
              m.local_rotations.row(t).segment<4>(4 * j).transpose();
          EXPECT_NEAR(q[2], 0.0, 1e-9) << m.name << " joint " << j;
          EXPECT_NEAR(q[3], 0.0, 1e-9) << m.name << " joint " << j;
          const double sign = j < 10 ? 1.0 : -1.0;
          const double angle = 2.0 * std::atan2(sign * q[1], std::abs(q[0])) *
                               (q[0] < 0 ? -1 : 1);
          EXPECT_GE(angle, -1e-9) << m.name << " frame " << t << " joint " << j;
        }
      }
    }
  }
}

TEST(GenerateOne, RecordsGaitParameters) {
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const SynthMotion walk = GenerateOne(Action::kWalk, seed, SynthOptions());
    EXPECT_GE(walk.parameters.step_frequency_hz, 1.4);
    EXPECT_LE(walk.parameters.step_frequency_hz, 2.2);
    const SynthMotion run = GenerateOne(Action::kRun, seed, SynthOptions());
    EXPECT_GE(run.parameters.step_frequency_hz, 2.5);
    EXPECT_LE(run.parameters.step_frequency_hz, 3.5);
    EXPECT_GT(run.parameters.speed_mps, walk.parameters.speed_mps);
    const SynthMotion squat = GenerateOne(Action::kSquat, seed, SynthOptions());
    EXPECT_EQ(squat.parameters.step_frequency_hz, 0.0);
    const SynthMotion turn =
        GenerateOne(Action::kTurnInPlace, seed, SynthOptions());
    EXPECT_GE(std::abs(turn.parameters.turn_angle_deg), 90.0);
    EXPECT_LE(std::abs(turn.parameters.turn_angle_deg), 180.0);
  }
}

TEST(GenerateOne, PlacementIsRandomUnlessDisabled) {
  SynthOptions options;
  const SynthMotion a = GenerateOne(Action::kSquat, 1, options);
  const SynthMotion b = GenerateOne(Action::kSquat, 2, options);
  EXPECT_NE(a.parameters.heading_rad, b.parameters.heading_rad);
  EXPECT_NE(a.parameters.start_x, b.parameters.start_x);
  options.random_placement = false;
  const SynthMotion c = GenerateOne(Action::kSquat, 1, options);
  EXPECT_NEAR(c.joints(0, 0), 0.0, 0.05);
  EXPECT_NEAR(c.joints(0, 2), 0.0, 0.05);
  // Facing +Z with the left hip at +X.
  EXPECT_GT(c.joints(0, 3 * 1), c.joints(0, 3 * 2));
}

TEST(ParseAction, RoundTripsEveryName) {
  for (Action action : AllActions()) {
    Action parsed;
    ASSERT_TRUE(ParseAction(ActionName(action), &parsed));
    EXPECT_EQ(parsed, action);
  }
  Action unused;
  EXPECT_FALSE(ParseAction("moonwalk", &unused));
}

TEST(SynthOptions, DefaultsPass) {
  EXPECT_NO_THROW(SynthOptions().Check("test.yaml"));
}

// Expects Check() to throw naming `key`.
void ExpectRejected(const SynthOptions& options, const std::string& key) {
  try {
    options.Check("test.yaml");
    ADD_FAILURE() << "accepted bad " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ingest.synthetic." + key) << e.what();
    EXPECT_EQ(e.source(), "test.yaml");
  }
}

TEST(SynthOptions, RejectsBadValues) {
  SynthOptions o;
  o.num_motions = 0;
  ExpectRejected(o, "num_motions");
  o = SynthOptions();
  o.min_seconds = 1.0;
  ExpectRejected(o, "min_seconds");
  o = SynthOptions();
  o.max_seconds = 12.0;
  ExpectRejected(o, "max_seconds");
  o = SynthOptions();
  o.min_seconds = 6.0;
  o.max_seconds = 5.0;
  ExpectRejected(o, "max_seconds");
  o = SynthOptions();
  o.min_seconds = std::nan("");
  ExpectRejected(o, "min_seconds");
  o = SynthOptions();
  o.threads = -1;
  ExpectRejected(o, "threads");
  o = SynthOptions();
  o.actions = {"walk", "moonwalk"};
  ExpectRejected(o, "actions");
  o = SynthOptions();
  o.actions = {"walk", "walk"};
  ExpectRejected(o, "actions");
}

TEST(SynthOptions, MessageNamesValueAndRule) {
  SynthOptions o;
  o.num_motions = -3;
  try {
    o.Check("configs/smoke.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "configs/smoke.yaml: ingest.synthetic.num_motions: must be >= "
                 "1, got -3");
  }
}

}  // namespace
}  // namespace comand::synth
