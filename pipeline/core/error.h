#pragma once
// Errors raised by bad input (config, CLI flag, data file). Internal
// invariants use glog CHECK instead (style.md §6).

#include <stdexcept>
#include <string>

namespace comand {

// A problem with user input. what() reads "<source>: <field>: <problem>"
// (the field part is omitted when empty), e.g.
// "out/clips.h5: /clips/000123/joint_vecs: expected shape [T, 263], got [4,
// 5]". `source` is a file path, optionally with ":LINE".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source,
             const std::string& field,
             const std::string& problem);

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_, field_, problem_;
};

// A request for a capability that this build does not contain (a stage that
// is not implemented yet, or the torch plugin that was not built). main()
// reports it and exits non-zero; it never produces output.
class NotAvailableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace comand
