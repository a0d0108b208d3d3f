#include "pipeline/core/mocap/mapping.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "pipeline/core/error.h"

namespace comand::mocap {
namespace {

const std::vector<std::string>& BandaiSpec() {
  static const std::vector<std::string> kSpec = {
      "pelvis=Hips",
      "left_hip=UpperLeg_L",
      "right_hip=UpperLeg_R",
      "spine1=Spine",
      "left_knee=LowerLeg_L",
      "right_knee=LowerLeg_R",
      "spine2=0.5*Spine+0.5*Chest",  // no BVH joint fits (SKELETON.md §6)
      "left_ankle=Foot_L",
      "right_ankle=Foot_R",
      "spine3=Chest",
      "left_foot=Toes_L",
      "right_foot=Toes_R",
      "neck=Neck",
      "left_collar=Shoulder_L",
      "right_collar=Shoulder_R",
      "head=Head",
      "left_shoulder=UpperArm_L",
      "right_shoulder=UpperArm_R",
      "left_elbow=LowerArm_L",
      "right_elbow=LowerArm_R",
      "left_wrist=Hand_L",
      "right_wrist=Hand_R",
  };
  return kSpec;
}

std::vector<std::string> IdentitySpec() {
  std::vector<std::string> spec;
  for (const char* name : motion::kJointNames) {
    spec.push_back(std::string(name) + "=" + name);
  }
  return spec;
}

std::string Trim(const std::string& s) {
  const char* kSpace = " \t\r\n";
  const size_t first = s.find_first_not_of(kSpace);
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(kSpace) - first + 1);
}

std::string JoinTargetNames() {
  std::string names;
  for (const char* name : motion::kJointNames) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return names;
}

int FindTarget(const std::string& name) {
  for (int j = 0; j < motion::kNumJoints; ++j) {
    if (name == motion::kJointNames[j]) return j;
  }
  return -1;
}

// Parses "[weight*]Joint"; returns false with `problem` set on bad input.
bool ParseTerm(const std::string& text,
               JointSource* term,
               std::string* problem) {
  const std::string trimmed = Trim(text);
  const size_t star = trimmed.find('*');
  std::string joint = trimmed;
  term->weight = 1.0;
  if (star != std::string::npos) {
    const std::string weight = Trim(trimmed.substr(0, star));
    const char* first = weight.data();
    const char* last = first + weight.size();
    const auto [ptr, ec] = std::from_chars(first, last, term->weight);
    if (weight.empty() || ec != std::errc() || ptr != last ||
        !std::isfinite(term->weight)) {
      *problem = "expected a number before '*', got '" + weight + "'";
      return false;
    }
    joint = Trim(trimmed.substr(star + 1));
  }
  if (joint.empty() || joint.find_first_of(" \t*=") != std::string::npos) {
    *problem = "expected a BVH joint name, got '" + joint + "'";
    return false;
  }
  term->bvh_joint = joint;
  return true;
}

}  // namespace

std::vector<std::string> BuiltinMappingNames() {
  return {"bandai", "humanml3d"};
}

JointMapping BuiltinMapping(const std::string& name,
                            const std::string& source,
                            const std::string& field) {
  JointMapping mapping;
  if (name == "bandai") {
    mapping = ParseJointMapping(BandaiSpec(), "built-in", "bandai");
  } else if (name == "humanml3d") {
    mapping = ParseJointMapping(IdentitySpec(), "built-in", "humanml3d");
  } else {
    throw InputError(
        source,
        field,
        "unknown joint mapping '" + name + "' (expected bandai or humanml3d)");
  }
  mapping.name = name;
  return mapping;
}

JointMapping ParseJointMapping(const std::vector<std::string>& spec,
                               const std::string& source,
                               const std::string& field,
                               const JointMapping* base) {
  JointMapping mapping;
  if (base != nullptr) mapping = *base;
  mapping.name = base != nullptr && spec.empty() ? base->name : "custom";
  std::array<bool, motion::kNumJoints> set{};
  for (size_t i = 0; i < spec.size(); ++i) {
    const std::string line_field = field + "[" + std::to_string(i) + "]";
    const std::string& line = spec[i];
    auto fail = [&](const std::string& problem) {
      throw InputError(source, line_field, problem + " in '" + line + "'");
    };
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
      fail("expected 'target=BvhJoint' or 'target=w*A+w*B'");
    const std::string target_name = Trim(line.substr(0, eq));
    const int target = FindTarget(target_name);
    if (target < 0) {
      fail("unknown target '" + target_name + "' (expected one of " +
           JoinTargetNames() + ")");
    }
    if (set[target]) fail("target '" + target_name + "' set twice");
    set[target] = true;
    std::vector<JointSource> terms;
    const std::string rhs = line.substr(eq + 1);
    double sum = 0.0;
    for (size_t start = 0;;) {
      const size_t plus = rhs.find('+', start);
      JointSource term;
      std::string problem;
      if (!ParseTerm(rhs.substr(start, plus - start), &term, &problem))
        fail(problem);
      sum += term.weight;
      terms.push_back(term);
      if (plus == std::string::npos) break;
      start = plus + 1;
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      std::ostringstream message;
      message << "weights sum to " << sum << ", expected 1";
      fail(message.str());
    }
    mapping.targets[target] = terms;
  }
  if (base == nullptr) {
    std::string unset;
    for (int j = 0; j < motion::kNumJoints; ++j) {
      if (!set[j])
        unset +=
            (unset.empty() ? "" : ", ") + std::string(motion::kJointNames[j]);
    }
    if (!unset.empty())
      throw InputError(source, field, "targets not set: " + unset);
  }
  return mapping;
}

std::vector<std::string> FormatJointMapping(const JointMapping& mapping) {
  std::vector<std::string> spec;
  for (int j = 0; j < motion::kNumJoints; ++j) {
    std::ostringstream line;
    line.precision(17);
    line << motion::kJointNames[j] << "=";
    for (size_t k = 0; k < mapping.targets[j].size(); ++k) {
      const JointSource& term = mapping.targets[j][k];
      if (k > 0) line << "+";
      if (term.weight != 1.0 || mapping.targets[j].size() > 1)
        line << term.weight << "*";
      line << term.bvh_joint;
    }
    spec.push_back(line.str());
  }
  return spec;
}

ResolvedMapping ResolveMapping(const JointMapping& mapping,
                               const BvhClip& clip,
                               const std::string& source) {
  ResolvedMapping resolved;
  for (int j = 0; j < motion::kNumJoints; ++j) {
    for (const JointSource& term : mapping.targets[j]) {
      const int index = clip.FindJoint(term.bvh_joint);
      if (index < 0) {
        std::string names;
        for (const BvhJoint& joint : clip.joints) {
          names += (names.empty() ? "" : ", ") + joint.name;
        }
        throw InputError(
            source,
            "joint mapping " + mapping.name + ": " + motion::kJointNames[j],
            "no BVH joint named '" + term.bvh_joint + "' (the file has " +
                names + ")");
      }
      resolved.terms[j].emplace_back(index, term.weight);
    }
  }
  return resolved;
}

RowMatrixXd ApplyMapping(const ResolvedMapping& mapping,
                         const RowMatrixXd& world_positions,
                         double scale) {
  RowMatrixXd joints =
      RowMatrixXd::Zero(world_positions.rows(), 3 * motion::kNumJoints);
  for (int j = 0; j < motion::kNumJoints; ++j) {
    for (const auto& [index, weight] : mapping.terms[j]) {
      joints.middleCols<3>(3 * j) +=
          (weight * scale) * world_positions.middleCols<3>(3 * index);
    }
  }
  return joints;
}

}  // namespace comand::mocap
