#pragma once
// A small HDF5 file decoded from fuzz bytes, for the targets that fuzz our
// HDF5 readers (fuzz_hdf5_reader.cc, fuzz_word_vectors.cc). Mutating the
// bytes of a real HDF5 file would mostly fuzz libhdf5's own superblock and
// B-tree code; decoding the bytes into objects instead reaches our checks:
// wrong type classes, ranks and shapes, scalar vs. array attributes, fixed
// vs. variable-length strings, and extents far larger than the file (chunked
// datasets that hold only their fill value).
//
// Encoding, one object after another until the bytes run out (at most 16):
//   op % 3 == 0  dataset: name, type, rank, dims, then the data bytes
//   op % 3 == 1  attribute: object ("/" or a name), key, kind, value bytes
//   op % 3 == 2  group: name
// Names and keys are indices into the given pools. An object HDF5 refuses
// to create (name taken, parent is a dataset) is skipped.

#include <string>
#include <vector>

namespace comand::fuzz {

// Writes the file decoded from `input` to `path` (truncating it).
void WriteFuzzHdf5(const std::string& path,
                   const std::string& input,
                   const std::vector<std::string>& names,
                   const std::vector<std::string>& keys);

}  // namespace comand::fuzz
