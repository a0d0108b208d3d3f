// Fuzzes the BVH parser (pipeline/core/mocap/bvh.h) on plain text, then the
// import path of `comand bvh` and the ingest (bvh_import.h): the Bandai joint
// mapping, forward kinematics and resampling to 20 fps.

#include <string_view>

#include "pipeline/core/mocap/bvh.h"
#include "tests/fuzz/bvh_import_fuzz.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzBvh(const std::string& input) {
  return Guard([&] {
    ImportBvhClip(mocap::ParseBvh(std::string_view(input), "fuzz.bvh"));
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzBvh)
