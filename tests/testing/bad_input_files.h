#pragma once
// Helpers of the bad-input tests (tests/e2e/bad_input_test.cc): broken
// files written byte by byte, and the checks of a clean rejection. Compiled
// into the test binaries that use them (they need comand_core).

#include <string>
#include <vector>

#include "tests/testing/test_util.h"

namespace comand::testing {

// The paths inside `dir` (recursively, relative to it), sorted; empty when
// `dir` does not exist.
std::vector<std::string> Listing(const std::string& dir);

// "a, b, c", or "(nothing)" for an empty list.
std::string Join(const std::vector<std::string>& items);

// Expects a clean rejection: ended by exit() (not by a signal) with a
// non-zero status, every one of `needles` on stderr, nothing on stdout, and
// `out_dir` (when not empty; empty before the command) still empty: no
// output, no temporary file. `what` names the case in failures.
void ExpectRejected(const ProcessResult& r,
                    const std::vector<std::string>& needles,
                    const std::string& out_dir,
                    const std::string& what);

// The bytes of a .npy file (version 1.0, header padded like numpy.save)
// with the header fields as given, e.g. NpyBytes("<f4", "True", "(2, 3)",
// data): any dtype, order or shape text, and `data` as it is.
std::string NpyBytes(const std::string& descr,
                     const std::string& fortran,
                     const std::string& shape,
                     const std::string& data);

// Writes / reads a file's bytes as they are (no gzip handling).
void WriteBytes(const std::string& path, const std::string& bytes);
std::string ReadBytes(const std::string& path);

// True when the build holds the libtorch plugin (libcomand_torch.so).
bool HaveTorchPlugin();

// Writes an evaluator weights file in the layout that `comand embed` loads
// (eval/torch/evaluator_model.h) with small sizes and arbitrary values:
// 263-d motions, movement encoder 8 -> 8, motion GRU 6, text GRU 5, word
// vectors 4-d, embeddings 3-d.
void WriteTinyEvaluatorWeights(const std::string& path);

}  // namespace comand::testing
