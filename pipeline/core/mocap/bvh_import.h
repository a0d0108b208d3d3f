#pragma once
// BVH file → the 22 HumanML3D joints in world coordinates (metres, Y up) at
// 20 fps: parse, forward kinematics, joint mapping, unit scale, resampling
// (SKELETON.md §7 steps 1–4). Not canonicalised: no floor, root or facing
// normalisation (that is `comand features`). Used by `comand bvh` and ingest.

#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/frame_rate.h"
#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/mapping.h"

namespace comand {
template <typename T>
class OptionList;  // pipeline/core/options.h
}  // namespace comand

namespace comand::mocap {

struct BvhImportOptions {
  std::string mapping = "bandai";         // built-in joint mapping (mapping.h):
                                          // bandai | humanml3d | "" (none)
  std::vector<std::string> mapping_spec;  // "target=w*A+w*B" lines that
                                          // override `mapping`'s targets; with
                                          // mapping "" they must set all 22
  double scale = 0.01;                    // file units → metres (cm: 0.01)
  double target_fps = kFps;               // output frame rate, Hz

  // Throws InputError(source, "<section>.<field>", ...) for the first bad
  // field: an unknown mapping, a bad spec line, scale or target_fps not a
  // finite number > 0. `source` is the config path.
  void Check(const std::string& source,
             const std::string& section = "bvh") const;
};

// The fields of a BVH import section (`ingest.bvh`; target_fps is not a
// key). Reading ends with Check(the section's source, its dotted path).
const OptionList<BvhImportOptions>& BvhImportOptionFields();

// The joint mapping the options select: the built-in `mapping` with
// `mapping_spec` applied. Throws InputError(source, "<section>.mapping..."),
// as Check() does.
JointMapping MappingFromOptions(const BvhImportOptions& options,
                                const std::string& source,
                                const std::string& section = "bvh");

// The longest clip the import accepts, (frames - 1) · Frame Time in seconds.
constexpr double kMaxBvhImportSeconds = 3600.0;

// A parsed clip → [M, 66] float64: target joint j of output frame k at
// columns 3j..3j+2, in file units × options.scale, at options.target_fps
// (the source rate comes from the clip's Frame Time, FpsFromFrameTime).
// Throws InputError(source, ...) for a clip without frames, one longer than
// kMaxBvhImportSeconds or a mapping joint the clip lacks; `source` names the
// clip.
RowMatrixXd BvhClipToHumanMl3dJoints(const BvhClip& clip,
                                     const JointMapping& mapping,
                                     const BvhImportOptions& options,
                                     const std::string& source);

// Reads `path` (.bvh or .bvh.gz) and returns [M, 66] world positions in
// metres, Y up, at options.target_fps (row-major: joint j of frame t at
// columns 3j..3j+2). Throws InputError naming the file, and the line for
// parse errors; a bad mapping in `options` is reported against "options".
RowMatrixXd LoadBvhAsHumanMl3dJoints(const std::string& path,
                                     const BvhImportOptions& options);

}  // namespace comand::mocap
