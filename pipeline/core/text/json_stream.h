#pragma once
// A small pull parser for large JSON files, read in fixed-size chunks so a
// 300 MB document never has to fit in memory as text or as a DOM. It knows
// the JSON grammar (RFC 8259) but nothing of any schema: the caller walks the
// document with BeginObject()/NextKey(), BeginArray()/NextElement() and
// reads scalars, or skips what it does not need with SkipValue().

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace comand::text {

class JsonStream {
 public:
  // The kinds of value a JSON document can hold next (kEnd: end of input).
  enum class Kind {
    kObject,
    kArray,
    kString,
    kNumber,
    kTrue,
    kFalse,
    kNull,
    kEnd
  };

  // Opens `path` for reading in chunks of `chunk_bytes` (> 0). Throws
  // InputError naming the path if it cannot be opened.
  explicit JsonStream(const std::string& path,
                      size_t chunk_bytes = size_t{4} << 20);
  ~JsonStream();
  JsonStream(const JsonStream&) = delete;
  JsonStream& operator=(const JsonStream&) = delete;

  // Skips whitespace and tells what comes next, without consuming it.
  // Throws on a character that cannot start a value.
  Kind Peek();

  // Consumes '{'. Then call NextKey() until it returns false.
  void BeginObject();
  // Inside an object: returns false after consuming the closing '}';
  // otherwise consumes the separator, reads the member name into *key and
  // consumes ':', so the member's value comes next.
  bool NextKey(std::string* key);
  // Consumes '['. Then call NextElement() until it returns false.
  void BeginArray();
  // Inside an array: returns false after consuming the closing ']';
  // otherwise consumes the separator so the next element's value comes next.
  bool NextElement();

  // Reads a string value into *out, decoding escapes (\uXXXX, surrogate
  // pairs included, becomes UTF-8).
  void ReadString(std::string* out);
  // Reads a number and returns its text, checked against the JSON number
  // grammar; valid until the next call.
  std::string_view ReadNumberText();
  // Reads a number as the nearest float / double.
  float ReadFloat();
  double ReadDouble();
  // Reads a number that must be an integer (e.g. "341478", or "2.0").
  int64_t ReadInt64();
  // Skips one whole value of any kind, nested containers included.
  void SkipValue();
  // Checks that only whitespace is left.
  void ExpectEnd();

  // Bytes consumed so far, and the file's size (for progress).
  int64_t Offset() const { return consumed_ + static_cast<int64_t>(pos_); }
  int64_t FileSize() const { return file_size_; }
  const std::string& path() const { return path_; }

  // Throws InputError "<path>: byte <offset>: <problem>".
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  // The next byte without consuming it, or -1 at the end of the input.
  int PeekByte() {
    if (pos_ == end_ && !Refill()) return -1;
    return static_cast<unsigned char>(buffer_[pos_]);
  }
  // Consumes and returns the next byte; fails at the end of the input.
  char GetByte();
  bool Refill();
  void SkipWhitespace();
  void Expect(char c);
  void ExpectWord(const char* word);
  uint32_t ReadHex4();
  // Inside the innermost container: whether no element was read yet.
  bool TakeFirst();

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  size_t pos_ = 0, end_ = 0;
  int64_t consumed_ = 0, file_size_ = 0;
  std::vector<bool> first_;  // one per open container
  std::string number_;       // text of the last number
};

}  // namespace comand::text
