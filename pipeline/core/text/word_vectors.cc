#include "pipeline/core/text/word_vectors.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"

namespace comand::text {
namespace {

std::string Lower(const std::string& word) {
  std::string out = word;
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string CacheDir() {
  const char* cache = std::getenv("COMAND_CACHE");
  if (cache != nullptr && *cache != '\0') return cache;
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr && *home != '\0' ? home : ".") +
         "/.cache/comand";
}

std::string DefaultWordVectorsPath() {
  return CacheDir() + "/" + kWordVectorsFileName;
}

WordVectors::WordVectors(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(path,
                     "",
                     "word-vector table not found; run "
                     "scripts/fetch-word-vectors.sh (or `make "
                     "vectors`) to download and convert it");
  }
  const Hdf5Reader reader(path);
  words_ = reader.ReadStrings("/words");
  std::vector<int64_t> shape;
  vectors_ = reader.ReadF32("/vectors", {-1, -1}, &shape);
  if (shape[0] != static_cast<int64_t>(words_.size())) {
    throw InputError(path,
                     "/vectors",
                     "expected " + std::to_string(words_.size()) +
                         " rows (one per word in /words), got " +
                         std::to_string(shape[0]));
  }
  if (shape[1] < 1)
    throw InputError(path, "/vectors", "expected at least 1 column, got 0");
  dim_ = static_cast<int>(shape[1]);
  if (reader.HasAttribute("/", "source"))
    source_ = reader.ReadAttribute("/", "source");
  index_.reserve(words_.size());
  for (size_t i = 0; i < words_.size(); ++i) {
    if (!index_.emplace(words_[i], static_cast<int64_t>(i)).second) {
      throw InputError(
          path,
          "/words",
          "duplicate word '" + words_[i] + "' at row " + std::to_string(i));
    }
  }
  const auto unk = index_.find("unk");
  if (unk == index_.end())
    throw InputError(path, "/words", "the word 'unk' is missing");
  unk_index_ = unk->second;
}

int64_t WordVectors::Index(const std::string& word) const {
  const auto it = index_.find(Lower(word));
  return it != index_.end() ? it->second : unk_index_;
}

bool WordVectors::Contains(const std::string& word) const {
  return index_.count(Lower(word)) > 0;
}

const float* WordVectors::Vector(int64_t index) const {
  CHECK(index >= 0 && index < Size())
      << "word index " << index << " of " << Size();
  return vectors_.data() + index * dim_;
}

Eigen::VectorXf WordVectors::Lookup(const std::string& word) const {
  return Eigen::Map<const Eigen::VectorXf>(Vector(Index(word)), dim_);
}

const std::string& WordVectors::Word(int64_t index) const {
  CHECK(index >= 0 && index < Size())
      << "word index " << index << " of " << Size();
  return words_[index];
}

}  // namespace comand::text
