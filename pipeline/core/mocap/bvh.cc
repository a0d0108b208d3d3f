#include "pipeline/core/mocap/bvh.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"

namespace comand::mocap {
namespace {

constexpr int kMaxDepth = 256;  // deeper nesting is a broken file, not a body

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
         c == '\v';
}

std::string Quote(std::string_view token) {
  if (token.size() > 40) return "'" + std::string(token.substr(0, 40)) + "...'";
  return "'" + std::string(token) + "'";
}

// Parses a whole token as a finite double. std::from_chars takes no leading
// '+', which some exporters write.
bool ParseDouble(std::string_view token, double* value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, *value);
  return ec == std::errc() && ptr == last && std::isfinite(*value);
}

// Whitespace tokenizer over the HIERARCHY section. Braces are tokens of their
// own even when glued to a word.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source)
      : pos_(text.data()), end_(text.data() + text.size()), source_(source) {}

  // The next token, or an empty view at the end of the text.
  std::string_view Next() {
    while (pos_ < end_ && IsSpace(*pos_)) {
      if (*pos_ == '\n') ++line_;
      ++pos_;
    }
    // At the end of the text, messages keep the line of the last token.
    if (pos_ < end_) token_line_ = line_;
    const char* start = pos_;
    if (pos_ < end_ && (*pos_ == '{' || *pos_ == '}')) {
      ++pos_;
    } else {
      while (pos_ < end_ && !IsSpace(*pos_) && *pos_ != '{' && *pos_ != '}') {
        ++pos_;
      }
    }
    return std::string_view(start, pos_ - start);
  }

  // "<source>:<line of the last token>".
  std::string Where() const {
    return source_ + ":" + std::to_string(token_line_);
  }

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) {
    throw InputError(Where(), field, problem);
  }

  // Consumes `keyword` or fails with "expected 'keyword', got '...'".
  void Expect(std::string_view keyword, const std::string& field) {
    const std::string_view token = Next();
    if (token != keyword) {
      Fail(field,
           "expected '" + std::string(keyword) + "', got " + Describe(token));
    }
  }

  double NextDouble(const std::string& field) {
    const std::string_view token = Next();
    double value = 0.0;
    if (!ParseDouble(token, &value)) {
      Fail(field, "expected a finite number, got " + Describe(token));
    }
    return value;
  }

  static std::string Describe(std::string_view token) {
    return token.empty() ? "end of file" : Quote(token);
  }

  // Moves past the rest of the current line; returns the line number of the
  // line that follows.
  int SkipLine() {
    while (pos_ < end_ && *pos_ != '\n') ++pos_;
    if (pos_ < end_) {
      ++pos_;
      ++line_;
    }
    return line_;
  }

  const char* pos() const { return pos_; }
  const char* end() const { return end_; }
  int line() const { return line_; }
  const std::string& source() const { return source_; }

 private:
  const char* pos_;
  const char* end_;
  const std::string& source_;
  int line_ = 1;
  int token_line_ = 1;
};

bool ParseChannelName(std::string_view name, BvhChannel* channel) {
  static constexpr BvhChannel kAll[] = {
      BvhChannel::kXposition,
      BvhChannel::kYposition,
      BvhChannel::kZposition,
      BvhChannel::kXrotation,
      BvhChannel::kYrotation,
      BvhChannel::kZrotation,
  };
  for (BvhChannel c : kAll) {
    if (name == BvhChannelName(c)) {
      *channel = c;
      return true;
    }
  }
  return false;
}

void ParseChannels(Lexer* lexer, const std::string& field, BvhJoint* joint) {
  const std::string_view count_token = lexer->Next();
  int count = -1;
  const auto [ptr, ec] = std::from_chars(
      count_token.data(), count_token.data() + count_token.size(), count);
  if (ec != std::errc() || ptr != count_token.data() + count_token.size() ||
      count < 0 || count > 6) {
    lexer->Fail(field,
                "CHANNELS: expected a channel count 0..6, got " +
                    Lexer::Describe(count_token));
  }
  for (int i = 0; i < count; ++i) {
    const std::string_view name = lexer->Next();
    BvhChannel channel;
    if (!ParseChannelName(name, &channel)) {
      lexer->Fail(field,
                  "unknown channel " + Lexer::Describe(name) +
                      " (expected Xposition, Yposition, Zposition, "
                      "Xrotation, Yrotation or Zrotation)");
    }
    for (BvhChannel seen : joint->channels) {
      if (seen == channel) {
        lexer->Fail(field, "channel " + Quote(name) + " listed twice");
      }
    }
    joint->channels.push_back(channel);
  }
}

Eigen::Vector3d ParseOffset(Lexer* lexer, const std::string& field) {
  Eigen::Vector3d offset;
  for (int k = 0; k < 3; ++k) offset[k] = lexer->NextDouble(field + ": OFFSET");
  return offset;
}

void ParseEndSite(Lexer* lexer, const std::string& field, BvhJoint* joint) {
  const std::string end_field = field + ": End Site";
  lexer->Expect("Site", field);
  if (joint->has_end_site) lexer->Fail(field, "more than one End Site");
  lexer->Expect("{", end_field);
  lexer->Expect("OFFSET", end_field);
  joint->end_site = ParseOffset(lexer, end_field);
  joint->has_end_site = true;
  lexer->Expect("}", end_field);
}

// Parses "<name> { ... }" after ROOT or JOINT and appends the joint and its
// descendants to `clip` in file order.
void ParseJoint(Lexer* lexer, int parent, int depth, BvhClip* clip) {
  const std::string_view name = lexer->Next();
  if (name.empty() || name == "{" || name == "}") {
    lexer->Fail("HIERARCHY",
                "expected a joint name, got " + Lexer::Describe(name));
  }
  const std::string field = "joint " + std::string(name);
  if (depth > kMaxDepth) lexer->Fail(field, "nested deeper than 256 joints");
  if (clip->FindJoint(name) >= 0) lexer->Fail(field, "joint name used twice");
  const int index = static_cast<int>(clip->joints.size());
  clip->joints.emplace_back();
  clip->joints.back().name = std::string(name);
  clip->joints.back().parent = parent;
  lexer->Expect("{", field);
  bool has_offset = false, has_channels = false;
  while (true) {
    const std::string_view token = lexer->Next();
    BvhJoint& joint = clip->joints[index];  // re-fetched: children reallocate
    if (token == "OFFSET") {
      if (has_offset) lexer->Fail(field, "OFFSET given twice");
      joint.offset = ParseOffset(lexer, field);
      has_offset = true;
    } else if (token == "CHANNELS") {
      if (has_channels) lexer->Fail(field, "CHANNELS given twice");
      ParseChannels(lexer, field, &joint);
      has_channels = true;
    } else if (token == "JOINT") {
      ParseJoint(lexer, index, depth + 1, clip);
    } else if (token == "End") {
      ParseEndSite(lexer, field, &joint);
    } else if (token == "}") {
      break;
    } else {
      lexer->Fail(field,
                  "expected OFFSET, CHANNELS, JOINT, End Site or '}', got " +
                      Lexer::Describe(token));
    }
  }
  if (!has_offset) lexer->Fail(field, "missing OFFSET");
}

// Reads "Frames: N" or "Frame Time: T"; `words` is the keyword split into
// tokens ("Frame", "Time"). Accepts the colon glued on or standing alone.
std::string_view ReadHeaderValue(Lexer* lexer,
                                 const std::vector<std::string>& words,
                                 const std::string& field) {
  for (size_t i = 0; i < words.size(); ++i) {
    std::string_view token = lexer->Next();
    const bool last = i + 1 == words.size();
    if (last && token == words[i]) {
      lexer->Expect(":", field);
    } else if (token != (last ? words[i] + ":" : words[i])) {
      lexer->Fail(field,
                  "expected '" + field + ":', got " + Lexer::Describe(token));
    }
  }
  return lexer->Next();
}

// "Hips Zrotation" for column `column` of a frame.
std::string ChannelLabel(const BvhClip& clip, int column) {
  for (const BvhJoint& joint : clip.joints) {
    const int c = column - joint.first_channel;
    if (c >= 0 && c < static_cast<int>(joint.channels.size())) {
      return joint.name + " " + BvhChannelName(joint.channels[c]);
    }
  }
  return "?";
}

// Parses the frame lines that follow "Frame Time:" into clip->channels.
void ParseFrames(Lexer* lexer,
                 int header_frames,
                 int header_line,
                 BvhClip* clip) {
  const int total = clip->NumChannels();
  const char* p = lexer->pos();
  const char* const end = lexer->end();
  int line = lexer->line();
  // A header larger than the text can hold must not allocate that much: every
  // value takes at least two bytes.
  const int64_t max_rows = static_cast<int64_t>(end - p) / (2 * total) + 1;
  const int rows = static_cast<int>(std::min<int64_t>(header_frames, max_rows));
  clip->channels.resize(rows, total);
  int frame = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(
        std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (eol == nullptr) eol = end;
    double* row = frame < rows ? clip->channels.row(frame).data() : nullptr;
    int count = 0;
    while (true) {
      while (p < eol && IsSpace(*p)) ++p;
      if (p == eol) break;
      const char* start = p;
      while (p < eol && !IsSpace(*p)) ++p;
      if (row != nullptr && count < total) {
        const std::string_view token(start, p - start);
        if (!ParseDouble(token, &row[count])) {
          throw InputError(lexer->source() + ":" + std::to_string(line),
                           "frame " + std::to_string(frame),
                           "value " + std::to_string(count) + " (" +
                               ChannelLabel(*clip, count) +
                               "): expected a finite number, got " +
                               Quote(token));
        }
      }
      ++count;
    }
    if (count > 0) {
      if (frame < header_frames && count != total) {
        throw InputError(lexer->source() + ":" + std::to_string(line),
                         "frame " + std::to_string(frame),
                         "expected " + std::to_string(total) + " values, got " +
                             std::to_string(count));
      }
      ++frame;
    }
    p = eol < end ? eol + 1 : end;
    ++line;
  }
  if (frame != header_frames) {
    throw InputError(lexer->source() + ":" + std::to_string(header_line),
                     "Frames",
                     "header says " + std::to_string(header_frames) +
                         " frames, file has " + std::to_string(frame));
  }
}

}  // namespace

const char* BvhChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

int BvhClip::FindJoint(std::string_view name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

BvhClip ParseBvh(std::string_view text, const std::string& source) {
  // A UTF-8 byte order mark is not part of the first keyword.
  if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) {
    text.remove_prefix(3);
  }
  Lexer lexer(text, source);
  BvhClip clip;
  lexer.Expect("HIERARCHY", "HIERARCHY");
  std::string_view token = lexer.Next();
  if (token != "ROOT") {
    lexer.Fail("HIERARCHY", "expected 'ROOT', got " + Lexer::Describe(token));
  }
  while (token == "ROOT") {
    ParseJoint(&lexer, -1, 0, &clip);
    token = lexer.Next();
  }
  if (token.empty()) lexer.Fail("MOTION", "missing MOTION section");
  if (token == "}") lexer.Fail("HIERARCHY", "unmatched '}'");
  if (token != "MOTION") {
    lexer.Fail("HIERARCHY",
               "expected 'ROOT' or 'MOTION', got " + Lexer::Describe(token));
  }
  int total = 0;
  for (BvhJoint& joint : clip.joints) {
    joint.first_channel = total;
    total += static_cast<int>(joint.channels.size());
  }
  if (total == 0) lexer.Fail("HIERARCHY", "no joint has CHANNELS");

  const std::string_view frames_token =
      ReadHeaderValue(&lexer, {"Frames"}, "Frames");
  const int frames_line = lexer.line();
  int frames = -1;
  const char* frames_end = frames_token.data() + frames_token.size();
  const auto [ptr, ec] =
      std::from_chars(frames_token.data(), frames_end, frames);
  if (ec != std::errc() || ptr != frames_end || frames < 0) {
    lexer.Fail(
        "Frames",
        "expected a frame count >= 0, got " + Lexer::Describe(frames_token));
  }
  const std::string_view time_token =
      ReadHeaderValue(&lexer, {"Frame", "Time"}, "Frame Time");
  if (!ParseDouble(time_token, &clip.frame_time) || clip.frame_time <= 0.0) {
    lexer.Fail(
        "Frame Time",
        "expected seconds per frame > 0, got " + Lexer::Describe(time_token));
  }
  lexer.SkipLine();
  clip.channels.resize(0, total);
  ParseFrames(&lexer, frames, frames_line, &clip);
  return clip;
}

BvhClip ReadBvh(const std::string& path) {
  const std::string text = ReadFile(path);
  return ParseBvh(text, path);
}

}  // namespace comand::mocap
