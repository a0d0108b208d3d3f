#pragma once
// Whole-file reads and crash-safe writes. Every artifact is written to
// "<path>.tmp<pid>" and renamed onto <path>, so a killed process never leaves
// a half-written file under the final name (architecture.md §4).

#include <string>

namespace comand {

// The temporary name used for `path`: "<path>.tmp<pid>". Its last extension
// is the only one that differs from `path`, which keeps torch::save's inner
// archive folder name (the file name minus its last extension) stable.
std::string TempPathFor(const std::string& path);

// Reads a whole file. Files ending in ".gz" are decompressed (gzip); other
// files are read as they are. Throws InputError naming the path.
std::string ReadFile(const std::string& path);

// Writes `bytes` to a temporary file beside `path`, flushes it to disk and
// renames it onto `path`. Throws InputError on any I/O failure (full disk,
// unwritable folder) after removing the temporary file.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// Renames `from` onto `to` (same folder), after fsync of `from`. Throws
// InputError naming both paths on failure.
void CommitFile(const std::string& from, const std::string& to);

// Removes leftovers "<anything>.tmp<digits>" directly inside `dir` (from a
// killed run), and with `recursive` also inside its subfolders (a stage's
// samples/, checkpoints/). Returns how many were removed.
int RemoveTempFiles(const std::string& dir, bool recursive = false);

// Hex SHA-256 of a file's bytes / of a string.
std::string Sha256File(const std::string& path);
std::string Sha256Hex(const std::string& bytes);

}  // namespace comand
