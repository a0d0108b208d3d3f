// Fuzzes the HumanML3D caption reader (pipeline/core/text/captions.h): a
// texts/<name>.txt file of `caption#tokens#start#end` lines, read both ways
// (skipping bad lines, and throwing on the first), then what the ingest does
// with each caption (mirroring, frame ranges).

#include <vector>

#include "pipeline/core/text/captions.h"
#include "tests/fuzz/fuzz_targets.h"

namespace comand::fuzz {

Outcome FuzzCaptions(const std::string& input) {
  const std::string path = WriteScratchFile("fuzz.txt", input);
  std::vector<std::string> errors;
  for (const text::Caption& caption : text::ReadCaptionFile(path, &errors)) {
    text::MirrorCaption(caption);
    if (!text::CoversWholeMotion(caption)) text::FrameRange(caption);
  }
  return Guard([&] { text::ReadCaptionFile(path, nullptr); });
}

}  // namespace comand::fuzz

COMAND_FUZZ_ENTRY(comand::fuzz::FuzzCaptions)
