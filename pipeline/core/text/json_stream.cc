#include "pipeline/core/text/json_stream.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include <glog/logging.h>

#include "pipeline/core/error.h"

namespace comand::text {
namespace {

// Describes byte `c` (-1: end of input) for messages.
std::string Describe(int c) {
  if (c < 0) return "end of file";
  if (c >= 0x20 && c < 0x7f)
    return std::string("'") + static_cast<char>(c) + "'";
  char hex[16];
  std::snprintf(hex, sizeof(hex), "0x%02x", c);
  return std::string("byte ") + hex;
}

constexpr const char* kTruncated = "unexpected end of file (truncated JSON?)";

bool IsDigit(int c) { return c >= '0' && c <= '9'; }

// The JSON number grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
bool IsJsonNumber(const std::string& s) {
  size_t i = 0;
  const auto digits = [&] {
    const size_t begin = i;
    while (i < s.size() && IsDigit(s[i])) ++i;
    return i > begin;
  };
  if (i < s.size() && s[i] == '-') ++i;
  if (i < s.size() && s[i] == '0') {
    ++i;
  } else if (!digits()) {
    return false;
  }
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (!digits()) return false;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (!digits()) return false;
  }
  return i == s.size();
}

void AppendUtf8(uint32_t code, std::string* out) {
  if (code < 0x80) {
    out->push_back(static_cast<char>(code));
  } else if (code < 0x800) {
    out->push_back(static_cast<char>(0xc0 | (code >> 6)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  } else if (code < 0x10000) {
    out->push_back(static_cast<char>(0xe0 | (code >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  } else {
    out->push_back(static_cast<char>(0xf0 | (code >> 18)));
    out->push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  }
}

}  // namespace

JsonStream::JsonStream(const std::string& path, size_t chunk_bytes)
    : path_(path), buffer_(chunk_bytes) {
  CHECK_GT(chunk_bytes, 0u);
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) throw InputError(path, "", "cannot open for reading");
  std::error_code ec;
  file_size_ = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  if (ec) file_size_ = 0;
}

JsonStream::~JsonStream() {
  if (file_ != nullptr) std::fclose(file_);
}

void JsonStream::Fail(const std::string& problem) const {
  throw InputError(path_, "byte " + std::to_string(Offset()), problem);
}

bool JsonStream::Refill() {
  consumed_ += static_cast<int64_t>(end_);
  pos_ = end_ = 0;
  end_ = std::fread(buffer_.data(), 1, buffer_.size(), file_);
  if (end_ == 0 && std::ferror(file_)) Fail("read error");
  return end_ > 0;
}

char JsonStream::GetByte() {
  const int c = PeekByte();
  if (c < 0) Fail(kTruncated);
  ++pos_;
  return static_cast<char>(c);
}

void JsonStream::SkipWhitespace() {
  while (true) {
    const int c = PeekByte();
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return;
    ++pos_;
  }
}

void JsonStream::Expect(char c) {
  SkipWhitespace();
  const int got = PeekByte();
  if (got < 0) Fail(kTruncated);
  if (got != static_cast<unsigned char>(c)) {
    Fail(std::string("expected '") + c + "', got " + Describe(got));
  }
  ++pos_;
}

void JsonStream::ExpectWord(const char* word) {
  for (const char* p = word; *p != '\0'; ++p) {
    const int got = PeekByte();
    if (got != static_cast<unsigned char>(*p)) {
      Fail(std::string("expected '") + word + "', got " + Describe(got));
    }
    ++pos_;
  }
}

JsonStream::Kind JsonStream::Peek() {
  SkipWhitespace();
  const int c = PeekByte();
  switch (c) {
    case -1:
      return Kind::kEnd;
    case '{':
      return Kind::kObject;
    case '[':
      return Kind::kArray;
    case '"':
      return Kind::kString;
    case 't':
      return Kind::kTrue;
    case 'f':
      return Kind::kFalse;
    case 'n':
      return Kind::kNull;
    default:
      if (c == '-' || IsDigit(c)) return Kind::kNumber;
      Fail("expected a JSON value, got " + Describe(c));
  }
}

bool JsonStream::TakeFirst() {
  CHECK(!first_.empty()) << "NextKey/NextElement outside a container";
  const bool first = first_.back();
  first_.back() = false;
  return first;
}

void JsonStream::BeginObject() {
  Expect('{');
  first_.push_back(true);
}

bool JsonStream::NextKey(std::string* key) {
  SkipWhitespace();
  int c = PeekByte();
  if (c < 0) Fail(kTruncated);
  if (c == '}') {
    ++pos_;
    first_.pop_back();
    return false;
  }
  if (!TakeFirst()) {
    if (c != ',') Fail("expected ',' or '}' in an object, got " + Describe(c));
    ++pos_;
    SkipWhitespace();
    c = PeekByte();
  }
  if (c != '"') Fail("expected a member name (a string), got " + Describe(c));
  ReadString(key);
  Expect(':');
  return true;
}

void JsonStream::BeginArray() {
  Expect('[');
  first_.push_back(true);
}

bool JsonStream::NextElement() {
  SkipWhitespace();
  const int c = PeekByte();
  if (c < 0) Fail(kTruncated);
  if (c == ']') {
    ++pos_;
    first_.pop_back();
    return false;
  }
  if (!TakeFirst()) {
    if (c != ',') Fail("expected ',' or ']' in an array, got " + Describe(c));
    ++pos_;
  }
  return true;
}

uint32_t JsonStream::ReadHex4() {
  uint32_t code = 0;
  for (int i = 0; i < 4; ++i) {
    const char c = GetByte();
    code <<= 4;
    if (IsDigit(c)) {
      code |= static_cast<uint32_t>(c - '0');
    } else if (c >= 'a' && c <= 'f') {
      code |= static_cast<uint32_t>(c - 'a' + 10);
    } else if (c >= 'A' && c <= 'F') {
      code |= static_cast<uint32_t>(c - 'A' + 10);
    } else {
      Fail("bad \\u escape: " + Describe(static_cast<unsigned char>(c)) +
           " is not a hex digit");
    }
  }
  return code;
}

void JsonStream::ReadString(std::string* out) {
  out->clear();
  Expect('"');
  while (true) {
    // Fast path: copy plain bytes of the current chunk in one go.
    size_t run = pos_;
    while (run < end_ && buffer_[run] != '"' && buffer_[run] != '\\' &&
           static_cast<unsigned char>(buffer_[run]) >= 0x20) {
      ++run;
    }
    out->append(buffer_.data() + pos_, run - pos_);
    pos_ = run;
    if (pos_ == end_) {  // the chunk ended inside the string
      if (!Refill()) Fail(kTruncated);
      continue;
    }
    const char c = buffer_[pos_++];
    if (c == '"') return;
    if (static_cast<unsigned char>(c) < 0x20) {
      Fail("unescaped control character " +
           Describe(static_cast<unsigned char>(c)) + " in a string");
    }
    // c == '\\'
    const char e = GetByte();
    switch (e) {
      case '"':
        out->push_back('"');
        break;
      case '\\':
        out->push_back('\\');
        break;
      case '/':
        out->push_back('/');
        break;
      case 'b':
        out->push_back('\b');
        break;
      case 'f':
        out->push_back('\f');
        break;
      case 'n':
        out->push_back('\n');
        break;
      case 'r':
        out->push_back('\r');
        break;
      case 't':
        out->push_back('\t');
        break;
      case 'u': {
        uint32_t code = ReadHex4();
        if (code >= 0xd800 &&
            code < 0xdc00) {  // high surrogate: a low one must follow
          ExpectWord("\\u");
          const uint32_t low = ReadHex4();
          if (low < 0xdc00 || low >= 0xe000)
            Fail("bad \\u escape: unpaired surrogate");
          code = 0x10000 + ((code - 0xd800) << 10) + (low - 0xdc00);
        } else if (code >= 0xdc00 && code < 0xe000) {
          Fail("bad \\u escape: unpaired surrogate");
        }
        AppendUtf8(code, out);
        break;
      }
      default:
        Fail("bad escape '\\" + std::string(1, e) + "' in a string");
    }
  }
}

std::string_view JsonStream::ReadNumberText() {
  SkipWhitespace();
  number_.clear();
  while (true) {
    const int c = PeekByte();
    if (!(IsDigit(c) || c == '-' || c == '+' || c == '.' || c == 'e' ||
          c == 'E'))
      break;
    number_.push_back(static_cast<char>(c));
    ++pos_;
  }
  if (!IsJsonNumber(number_)) {
    Fail(number_.empty() ? "expected a number, got " + Describe(PeekByte())
                         : "bad number '" + number_ + "'");
  }
  return number_;
}

float JsonStream::ReadFloat() {
  const std::string_view text = ReadNumberText();
  float value = 0;
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    Fail("number '" + number_ + "' is out of range for float");
  }
  return value;
}

double JsonStream::ReadDouble() {
  const std::string_view text = ReadNumberText();
  double value = 0;
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    Fail("number '" + number_ + "' is out of range for double");
  }
  return value;
}

int64_t JsonStream::ReadInt64() {
  const double value = ReadDouble();
  // Exact for |value| < 2^53, far beyond any count or index in our files.
  if (value != std::floor(value) || std::fabs(value) > 9007199254740992.0) {
    Fail("expected an integer, got '" + number_ + "'");
  }
  return static_cast<int64_t>(value);
}

void JsonStream::SkipValue() {
  std::string scratch;
  switch (Peek()) {
    case Kind::kObject:
      BeginObject();
      while (NextKey(&scratch)) SkipValue();
      break;
    case Kind::kArray:
      BeginArray();
      while (NextElement()) SkipValue();
      break;
    case Kind::kString:
      ReadString(&scratch);
      break;
    case Kind::kNumber:
      ReadNumberText();
      break;
    case Kind::kTrue:
      ExpectWord("true");
      break;
    case Kind::kFalse:
      ExpectWord("false");
      break;
    case Kind::kNull:
      ExpectWord("null");
      break;
    case Kind::kEnd:
      Fail(kTruncated);
  }
}

void JsonStream::ExpectEnd() {
  SkipWhitespace();
  const int c = PeekByte();
  if (c >= 0) Fail("expected the end of the document, got " + Describe(c));
}

}  // namespace comand::text
