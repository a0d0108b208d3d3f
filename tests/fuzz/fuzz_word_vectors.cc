// Fuzzes the word-vector table reader (pipeline/core/text/word_vectors.h):
// /words, /vectors and the "source" attribute of a file decoded from the
// input by hdf5_fuzz_file.h, then lookups in the table it accepted.

#include <algorithm>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/text/word_vectors.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tests/fuzz/hdf5_fuzz_file.h"

namespace comand::fuzz {

Outcome FuzzWordVectors(const std::string& input) {
  const std::string path = WriteScratchFile("vectors.h5", "");
  WriteFuzzHdf5(path, input, {"/words", "/vectors", "/a"}, {"source", "x"});
  return Guard([&] {
    const text::WordVectors table(path);
    CHECK_EQ(table.Word(table.UnkIndex()), "unk");
    for (int64_t i = 0; i < std::min<int64_t>(table.Size(), 8); ++i) {
      const std::string& word = table.Word(i);
      // Lookups lower-case the word: only lower-case rows find themselves.
      if (std::none_of(word.begin(), word.end(), [](char c) {
            return c >= 'A' && c <= 'Z';
          })) {
        CHECK_EQ(table.Index(word), i) << "word '" << word << "'";
      }
      table.Lookup(word);
    }
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzWordVectors)
