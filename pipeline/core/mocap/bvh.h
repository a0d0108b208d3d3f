#pragma once
// BVH (Biovision Hierarchy) motion-capture files: the parsed clip and its
// parser. The parser keeps the file's units (the Bandai clips are in cm) and
// its joint order; forward kinematics is in fk.h, the mapping to the 22
// HumanML3D joints in mapping.h.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"

namespace comand::mocap {

// One channel of a joint, as named in a CHANNELS line.
enum class BvhChannel : uint8_t {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation,
};

// "Xposition", ..., "Zrotation".
const char* BvhChannelName(BvhChannel channel);

// True for the three rotation channels.
inline bool IsRotation(BvhChannel channel) {
  return channel >= BvhChannel::kXrotation;
}

// A ROOT or JOINT entry of the HIERARCHY section.
struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhClip::joints; -1 for a ROOT
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // OFFSET, file units,
                                                     // in the parent's frame
  std::vector<BvhChannel> channels;  // in file order (0 to 6, no repeats)
  int first_channel = 0;  // column of channels[0] in BvhClip::channels
  bool has_end_site = false;
  Eigen::Vector3d end_site = Eigen::Vector3d::Zero();  // End Site OFFSET, in
                                                       // this joint's frame
};

// A parsed BVH file. Joints are in file (depth-first) order, so every parent
// precedes its children; a file may hold several ROOT hierarchies.
struct BvhClip {
  std::vector<BvhJoint> joints;
  double frame_time = 0.0;  // seconds per frame ("Frame Time:"), > 0
  // [frames, total channels] in the file's units (position: file units,
  // rotation: degrees); row t is frame t, columns in joint-then-channel order
  // (joint j's channel c is column joints[j].first_channel + c).
  RowMatrixXd channels;

  int NumFrames() const { return static_cast<int>(channels.rows()); }
  int NumChannels() const { return static_cast<int>(channels.cols()); }
  // Index of the joint named `name`, or -1.
  int FindJoint(std::string_view name) const;
};

// Parses BVH text. `source` names the file in messages. Whitespace between
// tokens is free (spaces, tabs, trailing blanks, CRLF); each frame of the
// MOTION section must sit on its own line. Throws InputError with source
// "<source>:<line>" for a truncated or overlong frame ("frame 12: expected
// 132 values, got 80"; frames count from 0), a frame count that differs from
// the "Frames:" header, a value that is not a finite number, an unknown or
// repeated channel name, a missing MOTION section, bad nesting or a missing
// keyword.
BvhClip ParseBvh(std::string_view text, const std::string& source);

// Reads and parses a .bvh or .bvh.gz file (ReadFile decompresses). Throws
// InputError naming `path`.
BvhClip ReadBvh(const std::string& path);

}  // namespace comand::mocap
