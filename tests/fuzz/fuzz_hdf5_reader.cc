// Fuzzes the HDF5 reading layer (pipeline/core/hdf5_io.h) the way the
// evaluator weights loader (eval/torch/evaluator_model.h) uses it: group
// listings, dataset shapes, typed reads, the word table and the string
// attributes on "/". The loader itself needs libtorch, which the fuzz build
// leaves out (COMAND_WITH_TORCH=OFF); its own checks are shape comparisons
// on what these calls return. The input is decoded into a file by
// hdf5_fuzz_file.h.

#include <vector>

#include "pipeline/core/hdf5_io.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tests/fuzz/hdf5_fuzz_file.h"

namespace comand::fuzz {
namespace {

// Datasets and groups of the weights file, and some of no meaning.
const std::vector<std::string> kNames = {
    "/movement_encoder/main.0.weight",
    "/movement_encoder/main.0.bias",
    "/text_encoder/gru.weight_ih_l0",
    "/motion_encoder/hidden",
    "/stats/mean",
    "/stats/std",
    "/words/words",
    "/words/vectors",
    "/words",
    "/stats",
    "/a",
    "/a/b",
};
const std::vector<std::string> kKeys = {
    "format", "version", "unit_length", "max_text_len", "source", "dim_pose"};

// Every read of `name`; each may reject on its own.
void ReadAll(const Hdf5Reader& reader, const std::string& name) {
  Guard([&] { reader.List(name); });
  Guard([&] { reader.Shape(name); });
  Guard([&] { reader.ReadF32(name); });
  Guard([&] { reader.ReadF64(name, {-1}); });
  Guard([&] { reader.ReadI32(name); });
  Guard([&] { reader.ReadI64(name, {-1, -1}); });
  Guard([&] { reader.ReadU8(name); });
  Guard([&] { reader.ReadMatrixF32(name, -1); });
  Guard([&] { reader.ReadMatrixF64(name, 3); });
  Guard([&] { reader.ReadStrings(name); });
  for (const std::string& key : kKeys) {
    Guard([&] { reader.ReadAttribute(name, key); });
  }
}

}  // namespace

Outcome FuzzHdf5Reader(const std::string& input) {
  const std::string path = WriteScratchFile("fuzz.h5", "");
  WriteFuzzHdf5(path, input, kNames, kKeys);
  return Guard([&] {
    const Hdf5Reader reader(path);
    ReadAll(reader, "/");
    for (const std::string& name : kNames) ReadAll(reader, name);
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzHdf5Reader)
