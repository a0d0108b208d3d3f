// Fuzzes the converter of the word-vector package's JSON
// (pipeline/core/text/word_vectors_json.h) and its pull parser
// (json_stream.h), then loads the table it wrote (word_vectors.h). The first
// byte picks the chunk size (1..16 bytes), so that tokens straddle chunk
// boundaries; the rest is the JSON document.

#include "pipeline/core/text/word_vectors.h"
#include "pipeline/core/text/word_vectors_json.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzWordVectorsJson(const std::string& input) {
  if (input.empty()) return Outcome::kRejected;
  const size_t chunk_bytes = static_cast<unsigned char>(input[0]) % 16 + 1;
  const std::string json = WriteScratchFile("vectors.json", input.substr(1));
  const std::string h5 = WriteScratchFile("vectors.h5", "");
  return Guard([&] {
    text::ConvertWordVectorsJson(json, h5, "fuzz", chunk_bytes);
    const text::WordVectors table(h5);
    table.Lookup("unk");
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzWordVectorsJson)
