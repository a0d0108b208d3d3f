#pragma once
// Internal to comand_synth: the action library. Each builder fills one clip
// of ctx.num_frames frames in the action frame (origin, facing +Z) from its
// own random draws; synth.cc then enforces leg reach, solves the poses and
// places the clip in the world.
//
// Files: locomotion.cc (walk, run), turn.cc (turn in place), gestures.cc
// (kicks, punch, waves), jumps.cc (jump, jumping jack), whole_body.cc
// (squat, sit down).

#include <array>
#include <vector>

#include "pipeline/core/synth/body.h"
#include "pipeline/core/synth/synth.h"

namespace comand::synth {

struct ActionContext {
  int num_frames = 0;  // T (40..200)
  Style style;         // the motion's style draw
  double Duration() const { return num_frames * kDt; }  // s
};

struct ActionClip {
  std::vector<BodyTargets> frames;  // [T]
  // [T]: generator contacts of the left ankle, left toe, right ankle and
  // right toe (the order of SynthMotion::contacts).
  std::vector<std::array<bool, 4>> contacts;
  SynthParameters params;  // the builder fills the fields it uses
};

// Every frame standing (StandingPose + idle sway), all contacts on.
void FillStanding(const ActionContext& ctx, ActionClip* clip);

void BuildWalk(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildRun(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildTurnInPlace(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildKick(int side, const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildPunch(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildWave(int side, const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildJump(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildJumpingJack(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildSquat(const ActionContext& ctx, Rng* rng, ActionClip* clip);
void BuildSitDown(const ActionContext& ctx, Rng* rng, ActionClip* clip);

}  // namespace comand::synth
