#pragma once
// Shared pieces of the libFuzzer targets in tests/fuzz (issue #9).
//
// Each fuzz_<name>.cc defines `Outcome Fuzz<Name>(const std::string& input)`,
// which runs one parser of outside input on `input`, and ends with
// COMAND_FUZZ_ENTRY(Fuzz<Name>). Built as a fuzzer (COMAND_FUZZ_MAIN defined)
// that macro defines LLVMFuzzerTestOneInput; in the regular build the same
// function runs the committed regression inputs (fuzz_regression_test.cc).
//
// An InputError is the parser's normal answer to bad input: the function
// returns kRejected. Any other exception leaves it: the fuzzer reports it as
// a crash (uncaught exception), the regression test as a failure.

#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/core/error.h"

namespace comand::fuzz {

enum class Outcome {
  kParsed,    // the input was accepted
  kRejected,  // the parser threw InputError
};

// "parsed" | "rejected".
const char* OutcomeName(Outcome outcome);

// Runs `parse()`; InputError becomes kRejected, anything else propagates.
template <typename Function>
Outcome Guard(Function&& parse) {
  try {
    parse();
    return Outcome::kParsed;
  } catch (const InputError&) {
    return Outcome::kRejected;
  }
}

// Writes `bytes` to "<per-process scratch folder>/<name>" and returns the
// path. The folder is made once per process under $TMPDIR (or /tmp) and
// removed at exit; one file per name is overwritten on each call.
std::string WriteScratchFile(const std::string& name, const std::string& bytes);

// Once per fuzzer process: glog prints errors only, so that warnings about
// skipped records do not flood the fuzzer's output.
void InitFuzzer();

}  // namespace comand::fuzz

#ifdef COMAND_FUZZ_MAIN
#define COMAND_FUZZ_ENTRY(function)                                         \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                      \
    comand::fuzz::InitFuzzer();                                             \
    return 0;                                                               \
  }                                                                         \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    function(std::string(reinterpret_cast<const char*>(data), size));       \
    return 0;                                                               \
  }
#else
#define COMAND_FUZZ_ENTRY(function)
#endif
