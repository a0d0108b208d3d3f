#include "pipeline/core/mocap/bvh_import.h"

#include <cmath>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/mocap/fk.h"
#include "pipeline/core/mocap/resample.h"
#include "pipeline/core/options.h"

namespace comand::mocap {
namespace {

void CheckPositive(const std::string& source,
                   const std::string& field,
                   double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream problem;
    problem << "must be a finite number > 0, got " << value;
    throw InputError(source, field, problem.str());
  }
}

}  // namespace

const OptionList<BvhImportOptions>& BvhImportOptionFields() {
  using O = BvhImportOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, mapping, "built-in joint mapping (mapping.h)")
                   .Documented("bandai | humanml3d | \"\" (none)"))
          .Add(COMAND_OPTION(O,
                             mapping_spec,
                             "\"target=w*A+w*B\" lines overriding mapping's "
                             "targets; with mapping \"\" they set all 22"))
          .Add(COMAND_OPTION(O, scale, "file units to metres (cm: 0.01)")
                   .Documented("> 0, finite"))
          .Add(COMAND_NOT_KEY(O, target_fps, "Hz: output frame rate"))
          .Checked([](const O& o, const ConfigNode& n) {
            o.Check(n.source(), n.path());
          });
  return list;
}

void BvhImportOptions::Check(const std::string& source,
                             const std::string& section) const {
  MappingFromOptions(*this, source, section);
  CheckPositive(source, section + ".scale", scale);
  CheckPositive(source, section + ".target_fps", target_fps);
}

JointMapping MappingFromOptions(const BvhImportOptions& options,
                                const std::string& source,
                                const std::string& section) {
  if (options.mapping.empty()) {
    return ParseJointMapping(
        options.mapping_spec, source, section + ".mapping_spec");
  }
  const JointMapping base =
      BuiltinMapping(options.mapping, source, section + ".mapping");
  if (options.mapping_spec.empty()) return base;
  return ParseJointMapping(
      options.mapping_spec, source, section + ".mapping_spec", &base);
}

RowMatrixXd BvhClipToHumanMl3dJoints(const BvhClip& clip,
                                     const JointMapping& mapping,
                                     const BvhImportOptions& options,
                                     const std::string& source) {
  if (clip.NumFrames() < 1)
    throw InputError(source, "Frames", "the clip has no frames");
  // A huge Frame Time would resample to more frames than memory (or an int)
  // holds: 2 frames 1e300 s apart.
  const double seconds = (clip.NumFrames() - 1) * clip.frame_time;
  if (seconds > kMaxBvhImportSeconds) {
    std::ostringstream problem;
    problem << clip.NumFrames() << " frames of " << clip.frame_time
            << " s last " << seconds << " s, longer than the "
            << kMaxBvhImportSeconds << " s an imported clip may last";
    throw InputError(source, "Frame Time", problem.str());
  }
  const ResolvedMapping resolved = ResolveMapping(mapping, clip, source);
  const RowMatrixXd joints =
      ApplyMapping(resolved, ComputeWorldPositions(clip), options.scale);
  return ResampleLinear(
      joints, FpsFromFrameTime(clip.frame_time), options.target_fps);
}

RowMatrixXd LoadBvhAsHumanMl3dJoints(const std::string& path,
                                     const BvhImportOptions& options) {
  options.Check("options");
  const JointMapping mapping = MappingFromOptions(options, "options");
  return BvhClipToHumanMl3dJoints(ReadBvh(path), mapping, options, path);
}

}  // namespace comand::mocap
