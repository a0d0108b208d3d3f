#include "pipeline/core/synth/synth.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <sstream>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/rotation.h"
#include "pipeline/core/options.h"
#include "pipeline/core/parallel.h"
#include "pipeline/core/synth/actions.h"
#include "pipeline/core/synth/captions.h"

namespace comand::synth {
namespace {

constexpr std::array<const char*, kNumActions> kActionNames = {
    "walk",
    "run",
    "jump",
    "kick_left",
    "kick_right",
    "punch",
    "wave_left_hand",
    "wave_right_hand",
    "squat",
    "jumping_jack",
    "sit_down",
    "turn_in_place"};
constexpr int kCaptionsPerMotion = 3;
constexpr double kPlacementRange = 2.0;  // m: start xz drawn in [−2, 2]²

std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string Key(const std::string& field) {
  return "ingest.synthetic." + field;
}

void Build(Action action,
           const ActionContext& ctx,
           Rng* rng,
           ActionClip* clip) {
  switch (action) {
    case Action::kWalk:
      return BuildWalk(ctx, rng, clip);
    case Action::kRun:
      return BuildRun(ctx, rng, clip);
    case Action::kJump:
      return BuildJump(ctx, rng, clip);
    case Action::kKickLeft:
      return BuildKick(kLeft, ctx, rng, clip);
    case Action::kKickRight:
      return BuildKick(kRight, ctx, rng, clip);
    case Action::kPunch:
      return BuildPunch(ctx, rng, clip);
    case Action::kWaveLeftHand:
      return BuildWave(kLeft, ctx, rng, clip);
    case Action::kWaveRightHand:
      return BuildWave(kRight, ctx, rng, clip);
    case Action::kSquat:
      return BuildSquat(ctx, rng, clip);
    case Action::kJumpingJack:
      return BuildJumpingJack(ctx, rng, clip);
    case Action::kSitDown:
      return BuildSitDown(ctx, rng, clip);
    case Action::kTurnInPlace:
      return BuildTurnInPlace(ctx, rng, clip);
  }
  LOG(FATAL) << "unknown action " << static_cast<int>(action);
}

// Solves every frame, places the clip in the world and fills the matrices.
void Export(const ActionClip& clip,
            double heading,
            const Vec3& start,
            SynthMotion* motion) {
  const int n = static_cast<int>(clip.frames.size());
  const Mat3 world_from_action = RotY(heading);
  motion->joints.resize(n, 3 * kNumJoints);
  motion->root_translation.resize(n, 3);
  motion->local_rotations.resize(n, 4 * kNumJoints);
  motion->contacts.resize(n, 4);
  for (int t = 0; t < n; ++t) {
    SolvedPose pose = SolvePose(clip.frames[t]);
    pose.local[0] = world_from_action * pose.local[0];
    for (int j = 0; j < kNumJoints; ++j) {
      const Vec3 p = world_from_action * pose.positions[j] + start;
      motion->joints.row(t).segment<3>(3 * j) = p;
      motion::Quat<double> q = motion::RotationToQuat<double>(pose.local[j]);
      // Keep each joint's quaternion on one hemisphere over time.
      if (t > 0 && q.dot(motion->local_rotations.row(t - 1)
                             .segment<4>(4 * j)
                             .transpose()) < 0.0) {
        q = -q;
      }
      motion->local_rotations.row(t).segment<4>(4 * j) = q;
    }
    motion->root_translation.row(t) = motion->joints.row(t).head<3>();
    for (int k = 0; k < 4; ++k)
      motion->contacts(t, k) = clip.contacts[t][k] ? 1 : 0;
  }
}

void CheckRange(const std::string& source,
                const std::string& field,
                double v,
                double lo,
                double hi) {
  if (!(v >= lo))
    throw InputError(
        source, Key(field), "must be >= " + Num(lo) + ", got " + Num(v));
  if (!(v <= hi))
    throw InputError(
        source, Key(field), "must be <= " + Num(hi) + ", got " + Num(v));
}

}  // namespace

const char* ActionName(Action action) {
  return kActionNames[static_cast<int>(action)];
}

std::vector<Action> AllActions() {
  std::vector<Action> actions;
  for (int i = 0; i < kNumActions; ++i)
    actions.push_back(static_cast<Action>(i));
  return actions;
}

bool ParseAction(const std::string& name, Action* action) {
  for (int i = 0; i < kNumActions; ++i) {
    if (name == kActionNames[i]) {
      *action = static_cast<Action>(i);
      return true;
    }
  }
  return false;
}

const OptionList<SynthOptions>& SynthOptionFields() {
  using O = SynthOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(
                   O, num_motions, "clips in total, round-robin over actions")
                   .Gt(0))
          .Add(COMAND_OPTION(O, min_seconds, "s: shortest clip").Ge(2))
          .Add(COMAND_OPTION(O, max_seconds, "s: longest clip")
                   .Le(10)
                   .Documented(">= min_seconds"))
          .Add(COMAND_NOT_KEY(O, seed, "motion i draws from seed + i (run)"))
          .Add(COMAND_OPTION(O, actions, "labels to generate; [] = all 12")
                   .Documented("action names"))
          .Add(COMAND_OPTION(O,
                             random_placement,
                             "random start heading and xz position; false: "
                             "the origin facing +Z"))
          .Add(COMAND_NOT_KEY(O, threads, "0 = all cores (run)"))
          .Checked([](const O& o, const ConfigNode& n) {
            SynthOptionFields().CheckRanges(o, n);
            CheckGe(n, "max_seconds", o.max_seconds, o.min_seconds);
            o.Check(n.source());
          });
  return list;
}

void SynthOptions::Check(const std::string& source) const {
  CheckRange(source, "num_motions", num_motions, 1, 1000000);
  CheckRange(source, "min_seconds", min_seconds, 2.0, 10.0);
  CheckRange(source, "max_seconds", max_seconds, 2.0, 10.0);
  if (max_seconds < min_seconds) {
    throw InputError(source,
                     Key("max_seconds"),
                     "must be >= min_seconds (" + Num(min_seconds) + "), got " +
                         Num(max_seconds));
  }
  if (std::ceil(min_seconds * kFps - 1e-9) >
      std::floor(max_seconds * kFps + 1e-9)) {
    throw InputError(
        source, Key("max_seconds"), "leaves no whole number of 20 fps frames");
  }
  if (threads < 0)
    throw InputError(
        source, Key("threads"), "must be >= 0, got " + Num(threads));
  std::set<std::string> seen;
  for (const std::string& name : actions) {
    Action action;
    if (!ParseAction(name, &action)) {
      std::string known;
      for (const char* a : kActionNames)
        known += std::string(known.empty() ? "" : ", ") + a;
      throw InputError(source,
                       Key("actions"),
                       "unknown action '" + name + "' (known: " + known + ")");
    }
    if (!seen.insert(name).second) {
      throw InputError(source, Key("actions"), "lists '" + name + "' twice");
    }
  }
}

std::string SynthCaption::JoinedTokens() const {
  std::string out;
  for (const std::string& token : tokens)
    out += (out.empty() ? "" : " ") + token;
  return out;
}

void FillStanding(const ActionContext& ctx, ActionClip* clip) {
  clip->frames.assign(ctx.num_frames, StandingPose(ctx.style));
  clip->contacts.assign(ctx.num_frames, {true, true, true, true});
  for (int f = 0; f < ctx.num_frames; ++f) {
    AddIdleMotion(f * kDt, ctx.style, 1.0, &clip->frames[f]);
  }
}

SynthMotion GenerateOne(Action action,
                        uint64_t seed,
                        const SynthOptions& options) {
  Rng rng(seed);
  ActionContext ctx;
  const int min_frames =
      static_cast<int>(std::ceil(options.min_seconds * kFps - 1e-9));
  const int max_frames =
      static_cast<int>(std::floor(options.max_seconds * kFps + 1e-9));
  CHECK_LE(min_frames, max_frames);
  ctx.num_frames = rng.Int(min_frames, max_frames);
  ctx.style = DrawStyle(&rng);
  ActionClip clip;
  Build(action, ctx, &rng, &clip);
  CHECK_EQ(static_cast<int>(clip.frames.size()), ctx.num_frames);
  CHECK_EQ(static_cast<int>(clip.contacts.size()), ctx.num_frames);
  std::vector<std::array<bool, 2>> planted(ctx.num_frames);
  for (int t = 0; t < ctx.num_frames; ++t) {
    for (int side : {kLeft, kRight}) {
      planted[t][side] =
          clip.contacts[t][2 * side] || clip.contacts[t][2 * side + 1];
    }
  }
  EnforceLegReach(planted, &clip.frames);
  const double heading =
      options.random_placement ? rng.Uniform(-kPi, kPi) : 0.0;
  const Vec3 start = options.random_placement
                         ? Vec3(rng.Uniform(-kPlacementRange, kPlacementRange),
                                0.0,
                                rng.Uniform(-kPlacementRange, kPlacementRange))
                         : Vec3::Zero();

  SynthMotion motion;
  motion.action = action;
  motion.action_name = ActionName(action);
  motion.action_id = static_cast<int>(action);
  motion.seed = seed;
  motion.name = "synth_" + std::to_string(seed) + "_" + motion.action_name;
  Export(clip, heading, start, &motion);
  motion.parameters = clip.params;
  motion.parameters.heading_rad = heading;
  motion.parameters.start_x = motion.joints(0, 0);
  motion.parameters.start_z = motion.joints(0, 2);
  motion.captions =
      PickCaptions(action, motion.parameters, kCaptionsPerMotion, &rng);
  return motion;
}

std::vector<SynthMotion> GenerateSynthetic(const SynthOptions& options) {
  options.Check("<synthetic>");
  std::vector<Action> actions;
  for (const std::string& name : options.actions) {
    Action action;
    CHECK(ParseAction(name, &action));
    actions.push_back(action);
  }
  if (actions.empty()) actions = AllActions();
  std::vector<SynthMotion> motions(options.num_motions);
  ParallelFor(
      options.num_motions, options.threads, Schedule::kDynamic, [&](int64_t i) {
        motions[i] =
            GenerateOne(actions[i % actions.size()], options.seed + i, options);
      });
  return motions;
}

}  // namespace comand::synth
