#pragma once
// Helpers shared by every test binary (target comand_testing).

#include <string>

namespace comand::testing {

// A fresh, empty directory for the running test:
// <tmp>/comand_test/<Suite>.<Name> (removed and recreated on each call).
std::string TestDir();

// Absolute path of a file in the shared data folder (../shared beside the
// checkout, or $COMAND_SHARED): SharedPath("data/bandai/manifest.tsv").
std::string SharedPath(const std::string& relative);

// Path of the source tree / build tree (compile-time constants).
std::string SourceDir();
std::string BinaryDir();

}  // namespace comand::testing
