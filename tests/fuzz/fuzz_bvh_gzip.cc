// Fuzzes the gzip path of ReadFile (pipeline/core/file_util.cc) with the BVH
// reader behind it: the input is the bytes of a .bvh.gz file.

#include "pipeline/core/mocap/bvh.h"
#include "tests/fuzz/bvh_import_fuzz.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzBvhGzip(const std::string& input) {
  return Guard([&] {
    ImportBvhClip(mocap::ReadBvh(WriteScratchFile("fuzz.bvh.gz", input)));
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzBvhGzip)
