#pragma once
// Joint mappings from a BVH skeleton to the 22 HumanML3D joints
// (pipeline/core/motion/skeleton.h order). Each target joint is one BVH
// joint or an affine blend of BVH joints' world positions, e.g. the Bandai
// spine2 = 0.5·(Spine + Chest) (SKELETON.md §6).
//
// Config form: one string per target, "target=term+term+...", where a term is
// "[weight*]BvhJoint": "pelvis=Hips", "spine2=0.5*Spine+0.5*Chest",
// "head=1.5*Head+-0.5*Neck". Terms are separated by '+' only (a negative
// weight is written "+-0.5*Neck"); whitespace around tokens is ignored; a BVH
// joint name may hold any character but whitespace, '+', '*' and '='.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::mocap {

// One term of a blend: weight × world position of the BVH joint.
struct JointSource {
  std::string bvh_joint;
  double weight = 1.0;
};

// The sources of each HumanML3D joint; the weights of a target sum to 1.
struct JointMapping {
  std::string name;  // "bandai", "humanml3d", or "custom" once a spec applied
  std::array<std::vector<JointSource>, motion::kNumJoints> targets;
};

// Names of the built-in mappings:
//   "bandai"    the Bandai Namco skeleton (SKELETON.md §6);
//   "humanml3d" BVH joints named like the targets ("pelvis", ...), as
//               WriteHumanMl3dBvh writes them.
std::vector<std::string> BuiltinMappingNames();

// The built-in mapping `name`. Throws InputError(source, field, "unknown joint
// mapping 'x' (expected bandai or humanml3d)").
JointMapping BuiltinMapping(const std::string& name,
                            const std::string& source,
                            const std::string& field);

// Parses spec lines (config form above). Each line sets one target; with a
// `base`, the lines override its targets and the rest are kept, without one
// all 22 targets must be set. Throws InputError(source, "<field>[i]", ...)
// naming the line for an unknown target, a target set twice, a bad weight,
// an empty joint name or weights that do not sum to 1 (±1e-6), and
// InputError(source, field, ...) listing the targets left unset.
JointMapping ParseJointMapping(const std::vector<std::string>& spec,
                               const std::string& source,
                               const std::string& field,
                               const JointMapping* base = nullptr);

// The spec lines of `mapping`, one per target in target order; parsing them
// gives `mapping` back.
std::vector<std::string> FormatJointMapping(const JointMapping& mapping);

// A mapping bound to one clip: per target, (BVH joint index, weight) terms.
struct ResolvedMapping {
  std::array<std::vector<std::pair<int, double>>, motion::kNumJoints> terms;
};

// Looks up every BVH joint of `mapping` in `clip`. Throws InputError(source,
// "joint mapping <name>: <target>", "no BVH joint named 'Chest' (the file has
// joint_Root, Hips, ...)") for a missing joint; `source` names the clip.
ResolvedMapping ResolveMapping(const JointMapping& mapping,
                               const BvhClip& clip,
                               const std::string& source);

// Target joint positions from BVH world positions: `world_positions` is
// [frames, 3 * BVH joints] (ComputeWorldPositions); the result is
// [frames, 66], target j of frame t at columns 3j..3j+2, multiplied by
// `scale` (0.01 turns centimetres into metres).
RowMatrixXd ApplyMapping(const ResolvedMapping& mapping,
                         const RowMatrixXd& world_positions,
                         double scale);

}  // namespace comand::mocap
