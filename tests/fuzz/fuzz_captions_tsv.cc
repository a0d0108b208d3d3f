// Fuzzes the Bandai captions.tsv reader (pipeline/core/text/captions.h):
// header columns, field counts, tokens and duplicate paths.

#include "pipeline/core/text/captions.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzCaptionsTsv(const std::string& input) {
  return Guard([&] {
    for (const auto& [path, row] :
         text::ReadCaptionsTsv(WriteScratchFile("captions.tsv", input))) {
      for (const text::Caption& caption : row.captions)
        text::MirrorCaption(caption);
    }
  });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzCaptionsTsv)
