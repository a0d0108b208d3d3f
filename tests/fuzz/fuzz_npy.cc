// Fuzzes the .npy reader (pipeline/core/npy_io.h): the header dict, dtypes,
// byte order, Fortran order and the data size checks, then the typed reads
// that the ingest and the golden tests use.

#include <glog/logging.h>

#include "pipeline/core/npy_io.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzNpy(const std::string& input) {
  return Guard([&] {
    const NpyArray array = ParseNpy("fuzz.npy", input);
    // What was accepted must survive a write and a read unchanged.
    const NpyArray again = ParseNpy("round trip", SerializeNpy(array));
    CHECK(again.dtype == array.dtype && again.shape == array.shape &&
          again.bytes == array.bytes)
        << "npy round trip changed the array";
    const std::string path = WriteScratchFile("fuzz.npy", input);
    if (array.dtype == DType::kFloat32 || array.dtype == DType::kFloat64) {
      ReadNpyAsFloat(path, {}, /*require_finite=*/true, nullptr);
    } else {
      ReadNpyAsInt64(path, {}, nullptr);
    }
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzNpy)
