#include "pipeline/core/text/captions.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"

namespace comand::text {
namespace {

// Splits on every `sep`, keeping empty fields ("a##b" -> 3 fields).
std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t end = s.find(sep, begin);
    fields.push_back(s.substr(
        begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return fields;
    begin = end + 1;
  }
}

std::string StripCr(const std::string& line) {
  if (!line.empty() && line.back() == '\r')
    return line.substr(0, line.size() - 1);
  return line;
}

std::string Trim(const std::string& s) {
  size_t begin = 0, end = s.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin])))
    ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1])))
    --end;
  return s.substr(begin, end - begin);
}

// Seconds from a start/end field. from_chars is locale-independent and
// accepts "nan"/"NaN", which HumanML3D files contain and which reads as 0.
double ParseSeconds(const std::string& source,
                    const std::string& field,
                    const std::string& raw) {
  const std::string text = Trim(raw);
  double value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last) {
    throw InputError(
        source, field, "expected a number of seconds, got '" + raw + "'");
  }
  if (std::isnan(value)) return 0;
  if (!std::isfinite(value) || value < 0) {
    throw InputError(
        source,
        field,
        "expected a finite number of seconds >= 0, got '" + raw + "'");
  }
  return value;
}

// The mirror table, lower case. Compounds are looked up whole first.
const std::map<std::string, std::string>& MirrorTable() {
  static const std::map<std::string, std::string> table = {
      {"left", "right"},
      {"right", "left"},
      {"leftward", "rightward"},
      {"rightward", "leftward"},
      {"leftwards", "rightwards"},
      {"rightwards", "leftwards"},
      {"clockwise", "counterclockwise"},
      {"counterclockwise", "clockwise"},
      {"counter-clockwise", "clockwise"},
      {"anticlockwise", "clockwise"},
      {"anti-clockwise", "clockwise"},
  };
  return table;
}

bool IsAlpha(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}

// Gives `replacement` the case pattern of `original`: all upper (2+ letters),
// capitalised, or lower.
std::string MatchCase(const std::string& original, std::string replacement) {
  bool all_upper = original.size() > 1;
  for (char c : original) {
    if (IsAlpha(c) && !std::isupper(static_cast<unsigned char>(c)))
      all_upper = false;
  }
  if (all_upper) {
    for (char& c : replacement)
      c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  } else if (std::isupper(static_cast<unsigned char>(original[0]))) {
    replacement[0] = static_cast<char>(
        std::toupper(static_cast<unsigned char>(replacement[0])));
  }
  return replacement;
}

// Mirrors one word (letters, possibly with inner hyphens).
std::string MirrorWord(const std::string& word) {
  std::string lower = word;
  for (char& c : lower)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto& table = MirrorTable();
  const auto it = table.find(lower);
  if (it != table.end()) return MatchCase(word, it->second);
  if (word.find('-') == std::string::npos) return word;
  // Not a known compound: mirror each hyphen-separated part.
  std::string out;
  const std::vector<std::string> parts = Split(word, '-');
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += '-';
    out += MirrorWord(parts[i]);
  }
  return out;
}

}  // namespace

std::vector<Token> ParseTokens(const std::string& source,
                               const std::string& tokens,
                               const std::string& field) {
  std::vector<Token> out;
  std::istringstream in(tokens);
  std::string item;
  while (in >> item) {
    const std::string where =
        "token " + std::to_string(out.size() + 1) + " '" + item + "'";
    const size_t slash = item.rfind('/');
    if (slash == std::string::npos) {
      throw InputError(
          source, field, where + " has no '/' (expected word/POS)");
    }
    Token token{item.substr(0, slash), item.substr(slash + 1)};
    if (token.word.empty())
      throw InputError(source, field, where + " has an empty word");
    if (token.pos.empty())
      throw InputError(source, field, where + " has an empty POS tag");
    out.push_back(std::move(token));
  }
  return out;
}

Caption ParseCaptionLine(const std::string& source, const std::string& line) {
  const std::vector<std::string> fields = Split(StripCr(line), '#');
  if (fields.size() != 4) {
    throw InputError(source,
                     "",
                     "expected 4 '#'-separated fields, got " +
                         std::to_string(fields.size()));
  }
  Caption caption;
  caption.text = fields[0];
  if (Trim(caption.text).empty())
    throw InputError(source, "caption", "is empty");
  caption.tokens = ParseTokens(source, fields[1]);
  caption.start = ParseSeconds(source, "start", fields[2]);
  caption.end = ParseSeconds(source, "end", fields[3]);
  return caption;
}

std::vector<Caption> ReadCaptionFile(const std::string& path,
                                     std::vector<std::string>* errors) {
  const std::string bytes = ReadFile(path);
  std::vector<Caption> captions;
  std::istringstream in(bytes);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (Trim(line).empty()) continue;
    try {
      captions.push_back(
          ParseCaptionLine(path + ":" + std::to_string(number), line));
    } catch (const InputError& e) {
      if (errors == nullptr) throw;
      errors->push_back(e.what());
    }
  }
  return captions;
}

bool CoversWholeMotion(const Caption& caption) {
  return caption.start == 0 && caption.end == 0;
}

std::pair<int, int> FrameRange(const Caption& caption, int fps) {
  // Python's int() truncates toward zero; the times are >= 0. A frame past
  // the int range (a time of 1e300 s) is clamped to it, since converting it
  // would be undefined; the callers clip the range to the motion anyway.
  const auto frame = [fps](double seconds) {
    return static_cast<int>(
        std::clamp(seconds * fps,
                   static_cast<double>(std::numeric_limits<int>::min()),
                   static_cast<double>(std::numeric_limits<int>::max())));
  };
  return {frame(caption.start), frame(caption.end)};
}

std::string MirrorText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  size_t i = 0;
  while (i < text.size()) {
    if (!IsAlpha(text[i])) {
      out += text[i++];
      continue;
    }
    // A word: letters, with hyphens only between letters.
    size_t end = i;
    while (end < text.size() &&
           (IsAlpha(text[end]) || (text[end] == '-' && end + 1 < text.size() &&
                                   IsAlpha(text[end + 1])))) {
      ++end;
    }
    out += MirrorWord(text.substr(i, end - i));
    i = end;
  }
  return out;
}

Caption MirrorCaption(const Caption& caption) {
  Caption mirrored = caption;
  mirrored.text = MirrorText(caption.text);
  for (Token& token : mirrored.tokens) token.word = MirrorText(token.word);
  return mirrored;
}

std::map<std::string, CaptionRow> ReadCaptionsTsv(const std::string& path) {
  const std::string bytes = ReadFile(path);
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line))
    throw InputError(path, "", "empty file, expected a header line");
  const std::vector<std::string> header = Split(StripCr(line), '\t');
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  const std::vector<std::string> required = {"path",
                                             "content",
                                             "style",
                                             "verb",
                                             "caption_1",
                                             "caption_2",
                                             "caption_3",
                                             "tokens_1",
                                             "tokens_2",
                                             "tokens_3"};
  for (const std::string& name : required) {
    if (column.count(name) == 0)
      throw InputError(path + ":1", name, "missing column");
  }
  std::map<std::string, CaptionRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    line = StripCr(line);
    if (Trim(line).empty()) continue;
    const std::string source = path + ":" + std::to_string(number);
    const std::vector<std::string> fields = Split(line, '\t');
    if (fields.size() != header.size()) {
      throw InputError(source,
                       "",
                       "expected " + std::to_string(header.size()) +
                           " tab-separated fields, got " +
                           std::to_string(fields.size()));
    }
    const auto get = [&](const std::string& name) {
      return fields[column.at(name)];
    };
    CaptionRow row{get("content"), get("style"), get("verb"), {}};
    for (int k = 1; k <= 3; ++k) {
      Caption caption;
      caption.text = get("caption_" + std::to_string(k));
      if (Trim(caption.text).empty()) {
        throw InputError(source, "caption_" + std::to_string(k), "is empty");
      }
      const std::string tokens_field = "tokens_" + std::to_string(k);
      caption.tokens = ParseTokens(source, get(tokens_field), tokens_field);
      row.captions.push_back(std::move(caption));
    }
    const std::string clip = get("path");
    if (clip.empty()) throw InputError(source, "path", "is empty");
    if (!rows.emplace(clip, std::move(row)).second) {
      throw InputError(source, "path", "duplicate row for '" + clip + "'");
    }
  }
  return rows;
}

}  // namespace comand::text
