#pragma once
// Captions: HumanML3D texts/<name>.txt lines (humanml3d-format.md §11), the
// Bandai captions.tsv (data/bandai/README.md), sub-caption frame ranges and
// left/right mirroring of caption text.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/frame_rate.h"

namespace comand::text {

// One pre-tokenised word: "kick/VERB" -> {"kick", "VERB"} (spaCy universal
// POS tag as written in the data; NOUN and VERB words are lemmatised).
struct Token {
  std::string word;
  std::string pos;
};

// One caption of a motion (or of a part of it).
struct Caption {
  std::string text;           // the original description, as written
  std::vector<Token> tokens;  // word/POS pairs, in order (may be empty)
  double start = 0;           // seconds into the motion; 0, 0 = whole motion
  double end = 0;             // seconds; NaN in a file is read as 0
};

// Parses a HumanML3D caption line `caption#tokens#start#end`. `source` names
// the line in messages ("texts/000001.txt:3"). A trailing '\r' is ignored.
// Throws InputError "<source>: expected 4 '#'-separated fields, got 2", or
// names the field ("tokens", "start", "end", "caption") and the problem.
Caption ParseCaptionLine(const std::string& source, const std::string& line);

// Parses space-separated "word/POS" tokens ("a/DET man/NOUN"); runs of
// spaces are allowed. The split is at each token's last '/'. Throws
// InputError(source, field, ...) for a token without '/' or with an empty
// word or POS: "<source>: tokens: token 2 'man' has no '/' (expected
// word/POS)".
std::vector<Token> ParseTokens(const std::string& source,
                               const std::string& tokens,
                               const std::string& field = "tokens");

// Reads a texts/<name>.txt file (plain or .gz) and returns its good captions
// in file order. Blank lines are skipped. Each bad line is skipped and its
// message ("<path>:<line>: ...") appended to *errors; with errors == nullptr
// the first bad line throws instead. A missing file throws InputError.
std::vector<Caption> ReadCaptionFile(const std::string& path,
                                     std::vector<std::string>* errors);

// True when the caption covers the whole motion (start == end == 0).
bool CoversWholeMotion(const Caption& caption);

// The caption's feature frames [int(start·fps), int(end·fps)) as a
// {begin, end} pair, truncating like Python's int() and clamping to the int
// range. For a whole-motion caption this is {0, 0}: check
// CoversWholeMotion() first.
std::pair<int, int> FrameRange(const Caption& caption,
                               int fps = kFramesPerSecond);

// Mirrors one word or phrase: left <-> right, leftward(s) <-> rightward(s),
// clockwise <-> counterclockwise (counter-clockwise, anticlockwise and
// anti-clockwise become clockwise). Words are runs of letters (a hyphenated
// compound is tried whole, then part by part: "left-hand" -> "right-hand");
// case is kept ("Left" -> "Right", "LEFT" -> "RIGHT"); everything else,
// punctuation included, is copied unchanged. Like HumanML3D's mirrored
// texts it swaps every such word, whatever its sense ("he left" too).
std::string MirrorText(const std::string& text);

// The caption of the mirrored motion: MirrorText() applied to the text and to
// every token word; POS tags and times are kept.
Caption MirrorCaption(const Caption& caption);

// One row of a Bandai-style captions.tsv.
struct CaptionRow {
  std::string content;  // content label, e.g. "wave-left-hand"
  std::string style;    // style label, e.g. "normal"
  std::string verb;     // coarse verb, e.g. "wave"
  std::vector<Caption>
      captions;  // caption_1..3 with tokens_1..3; start = end = 0
};

// Reads a tab-separated captions.tsv: a header naming at least the columns
// path, content, style, verb, caption_1..3, tokens_1..3 (in any order), then
// one row per clip. Returns the rows keyed by `path` (relative to the
// folder of the file). Throws InputError naming "<path>:<line>" for a
// missing column, a row with the wrong number of fields, bad tokens or a
// duplicate path.
std::map<std::string, CaptionRow> ReadCaptionsTsv(const std::string& path);

}  // namespace comand::text
