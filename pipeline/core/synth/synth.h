#pragma once
// The built-in synthetic motion source (architecture.md §5): procedural
// clips of 12 distinct actions on the HumanML3D target skeleton, with known
// labels and template captions in HumanML3D's token format.
//
// Every motion is built as joint rotations on the target skeleton
// (skeleton.h: exact kTargetBoneLengths, FK along kParents) plus a root
// trajectory, at 20 fps, in world coordinates: metres, Y up, the floor at
// y = 0 with planted feet touching it, a random start position and heading.
// Planted feet do not slide: a two-bone analytic leg IK puts each ankle on a
// target that stays put while it is planted, and the toe joint stays put
// while the heel rolls up.
//
// Determinism: motion i of GenerateSynthetic draws from its own
// std::mt19937_64 seeded with `seed + i` and nothing else, so the same
// options give the same bits whatever the thread count.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand {
template <typename T>
class OptionList;  // pipeline/core/options.h
}  // namespace comand

namespace comand::synth {

enum class Action : int {
  kWalk = 0,
  kRun,
  kJump,
  kKickLeft,
  kKickRight,
  kPunch,
  kWaveLeftHand,
  kWaveRightHand,
  kSquat,
  kJumpingJack,
  kSitDown,
  kTurnInPlace,
};
constexpr int kNumActions = 12;

// Label of an action: "walk", "run", "jump", "kick_left", "kick_right",
// "punch", "wave_left_hand", "wave_right_hand", "squat", "jumping_jack",
// "sit_down", "turn_in_place". The action id is static_cast<int>(action).
const char* ActionName(Action action);
// All actions in id order.
std::vector<Action> AllActions();
// Parses a label; returns false for an unknown name.
bool ParseAction(const std::string& name, Action* action);

// Generator options (config section `ingest.synthetic`).
struct SynthOptions {
  int num_motions = 120;      // clips in total, spread round-robin over actions
  double min_seconds = 2.0;   // shortest clip (s), ≥ 2
  double max_seconds = 10.0;  // longest clip (s), ≤ 10
  uint64_t seed = 0;          // motion i draws from mt19937_64(seed + i)
  std::vector<std::string> actions;  // labels to generate; empty = all 12
  bool random_placement = true;      // random start heading and xz position;
                                     // false: start at the origin facing +Z
  int threads = 0;                   // 0 = all cores; never changes the output
  // Throws InputError(source, "ingest.synthetic.<field>", ...) naming the
  // first bad field.
  void Check(const std::string& source) const;
};

// The fields of the `ingest.synthetic` section (seed and threads are not
// keys: from the run). Reading checks the ranges (with the config lines),
// max_seconds >= min_seconds, then Check(the section's source).
const OptionList<SynthOptions>& SynthOptionFields();

// One caption in HumanML3D's texts/ format (humanml3d-format.md §11).
struct SynthCaption {
  std::string text;                  // lower case, ends with '.'
  std::vector<std::string> tokens;   // "word/POS": NOUN and VERB lemmatised
                                     // (except "left"), punctuation dropped
  std::string JoinedTokens() const;  // tokens joined by single spaces
};

// What the generator chose for one clip: the oracle values later checks
// compare against. Fields that do not apply to the action stay 0.
struct SynthParameters {
  double start_delay_s = 0.0;  // standing still before the action (s)
  double heading_rad = 0.0;    // initial facing in the world (rad, ψ of §1)
  double start_x = 0.0;        // initial pelvis x (m)
  double start_z = 0.0;        // initial pelvis z (m)
  double step_frequency_hz = 0.0;   // walk/run: foot contacts per second
                                    // (one step = one foot contact)
  double speed_mps = 0.0;           // walk/run: steady speed (m/s)
  double turn_rate_dps = 0.0;       // walk/run: path curvature (deg/s, + left)
  double cycle_frequency_hz = 0.0;  // periodic actions: cycles per second
                                    // (wave oscillations, jumping jacks,
                                    // punches, squats)
  int repetitions = 0;              // kicks, jumps, punches, squats, jack
                                    // cycles; turn_in_place: steps
  double turn_angle_deg = 0.0;      // turn_in_place: heading change (+ left)
  double amplitude = 0.0;   // jump: flight rise of the pelvis (m); jumping
                            // jack: hop height (m); kick: ankle height at
                            // full extension (m); squat: pelvis drop (m);
                            // sit_down: seated pelvis height (m); wave:
                            // forearm swing (rad)
  double distance_m = 0.0;  // jump: forward travel per jump (m)
  std::string variant;      // style choice ("standing_start", "forward",
                            // "arms_forward", "lead_left", ...)
};

// One generated clip.
struct SynthMotion {
  std::string name;  // "synth_<seed>_<action>"
  Action action = Action::kWalk;
  std::string action_name;       // ActionName(action)
  int action_id = 0;             // static_cast<int>(action)
  uint64_t seed = 0;             // the generator seed of this clip
  RowMatrixXd joints;            // [T, 66] f64: joint j of frame t at cols
                                 // 3j..3j+2 (m, world, Y up); 40 ≤ T ≤ 200
  RowMatrixXd root_translation;  // [T, 3] f64: pelvis position (= joint 0)
  RowMatrixXd local_rotations;   // [T, 88] f64: per joint j, cols 4j..4j+3,
                                 // the unit quaternion (w, x, y, z) of
                                 // parent_from_joint (joint 0: world from
                                 // pelvis), BVH convention: a joint's
                                 // rotation turns its children's offsets,
                                 // rest pose = raw offsets; sign-continuous
                                 // over time
  RowMatrixXi contacts;          // [T, 4] i32: generator's foot contacts (1 =
                                 // planted) of joints 7, 10, 8, 11 (left ankle,
                                 // left foot, right ankle, right foot)
  std::vector<SynthCaption> captions;  // 3 distinct phrasings
  SynthParameters parameters;
  int num_frames() const { return static_cast<int>(joints.rows()); }
};

// The clip of `action` drawn from mt19937_64(seed). `options` supplies the
// length range and placement; its num_motions/actions/seed are ignored.
SynthMotion GenerateOne(Action action,
                        uint64_t seed,
                        const SynthOptions& options);

// options.num_motions clips: clip i has action actions[i % n] (the listed
// actions, or all 12 in id order) and seed options.seed + i. Calls
// options.Check("<synthetic>") first.
std::vector<SynthMotion> GenerateSynthetic(const SynthOptions& options);

}  // namespace comand::synth
