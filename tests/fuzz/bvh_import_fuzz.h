#pragma once
// The BVH import of `comand bvh` and the ingest (pipeline/core/mocap/
// bvh_import.h) on a parsed clip, for fuzz_bvh.cc and fuzz_bvh_gzip.cc: the
// Bandai joint mapping, forward kinematics and resampling to 20 fps.

#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/bvh_import.h"

namespace comand::fuzz {

inline void ImportBvhClip(const mocap::BvhClip& clip) {
  const mocap::BvhImportOptions options;  // bandai mapping, cm, 20 fps
  const mocap::JointMapping mapping =
      mocap::MappingFromOptions(options, "options");
  mocap::BvhClipToHumanMl3dJoints(clip, mapping, options, "fuzz.bvh");
}

}  // namespace comand::fuzz
