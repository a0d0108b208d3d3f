#include "pipeline/core/text/word_vectors_json.h"

#include <unordered_set>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/logging.h"
#include "pipeline/core/text/json_stream.h"

namespace comand::text {
namespace {

constexpr int kDefaultDim = 100;  // the package's "dimensions"

// The scalar header fields; -1 = absent.
struct Header {
  int64_t size = -1, dimensions = -1, l2_norm_index = -1, word_index = -1;
};

// The table as it is parsed.
struct Table {
  int dim = kDefaultDim;
  std::vector<std::string> words;  // row order
  std::vector<float> vectors;      // [rows, dim] row-major
  std::unordered_set<std::string> seen;
  std::vector<std::string> listed;  // the "words" array, if any
  bool has_vectors = false, has_listed = false;
};

std::string Field(const std::string& word) {
  return "vectors[\"" + word + "\"]";
}

// Reads one "word": [v_0 .. v_{D-1}, l2norm, index] member.
void ReadVector(JsonStream* json, const std::string& word, Table* table) {
  const int64_t row = static_cast<int64_t>(table->words.size());
  const int dim = table->dim;
  if (json->Peek() != JsonStream::Kind::kArray)
    json->Fail(Field(word) + ": expected an array");
  json->BeginArray();
  int count = 0;
  int64_t index = -1;
  while (json->NextElement()) {
    if (count < dim) {
      table->vectors.push_back(json->ReadFloat());
    } else if (count == dim) {
      json->ReadDouble();  // the L2 norm: derived data, not stored
    } else if (count == dim + 1) {
      index = json->ReadInt64();
    } else {
      json->ReadNumberText();  // too many: counted and reported below
    }
    ++count;
  }
  if (count != dim + 2) {
    throw InputError(json->path(),
                     Field(word),
                     "expected " + std::to_string(dim + 2) + " numbers (" +
                         std::to_string(dim) +
                         " dimensions, the L2 norm, the word index), got " +
                         std::to_string(count));
  }
  if (index != row) {
    throw InputError(json->path(),
                     Field(word),
                     "word index (last number) is " + std::to_string(index) +
                         ", expected its row " + std::to_string(row));
  }
  if (!table->seen.insert(word).second) {
    throw InputError(json->path(),
                     Field(word),
                     "duplicate word (row " + std::to_string(row) + ")");
  }
  table->words.push_back(word);
}

void ReadVectors(JsonStream* json, const Header& header, Table* table) {
  if (json->Peek() != JsonStream::Kind::kObject)
    json->Fail("vectors: expected an object");
  table->has_vectors = true;
  if (header.dimensions > 0) table->dim = static_cast<int>(header.dimensions);
  if (header.size > 0) {
    table->words.reserve(header.size);
    table->seen.reserve(header.size);
    table->vectors.reserve(header.size * table->dim);
  }
  Progress progress("word vectors", std::max<int64_t>(header.size, 0));
  json->BeginObject();
  std::string word;
  while (json->NextKey(&word)) {
    ReadVector(json, word, table);
    if (table->words.size() % 4096 == 0) progress.Update(table->words.size());
  }
  progress.Update(table->words.size());
  progress.Finish();
}

void ReadWordList(JsonStream* json, Table* table) {
  if (json->Peek() != JsonStream::Kind::kArray)
    json->Fail("words: expected an array");
  table->has_listed = true;
  json->BeginArray();
  std::string word;
  while (json->NextElement()) {
    if (json->Peek() != JsonStream::Kind::kString)
      json->Fail("words: expected a string");
    json->ReadString(&word);
    table->listed.push_back(word);
  }
}

int64_t ReadCount(JsonStream* json, const std::string& key) {
  if (json->Peek() != JsonStream::Kind::kNumber)
    json->Fail(key + ": expected a number");
  return json->ReadInt64();
}

// Cross-checks the header and the word list against the vectors.
void CheckTable(const std::string& path,
                const Header& header,
                const Table& table) {
  if (!table.has_vectors)
    throw InputError(
        path, "vectors", "missing (expected an object of word vectors)");
  const int64_t rows = static_cast<int64_t>(table.words.size());
  if (rows == 0) throw InputError(path, "vectors", "is empty");
  if (header.dimensions >= 0 && header.dimensions != table.dim) {
    throw InputError(path,
                     "dimensions",
                     "is " + std::to_string(header.dimensions) +
                         " but the vectors were read with " +
                         std::to_string(table.dim) +
                         " (it must come before \"vectors\")");
  }
  if (header.l2_norm_index >= 0 && header.l2_norm_index != table.dim) {
    throw InputError(path,
                     "l2NormIndex",
                     "expected " + std::to_string(table.dim) + ", got " +
                         std::to_string(header.l2_norm_index));
  }
  if (header.word_index >= 0 && header.word_index != table.dim + 1) {
    throw InputError(path,
                     "wordIndex",
                     "expected " + std::to_string(table.dim + 1) + ", got " +
                         std::to_string(header.word_index));
  }
  if (header.size >= 0 && header.size != rows) {
    throw InputError(path,
                     "size",
                     "is " + std::to_string(header.size) +
                         " but \"vectors\" has " + std::to_string(rows) +
                         " words");
  }
  if (!table.has_listed) return;
  if (static_cast<int64_t>(table.listed.size()) != rows) {
    throw InputError(path,
                     "words",
                     "has " + std::to_string(table.listed.size()) +
                         " entries but \"vectors\" has " +
                         std::to_string(rows));
  }
  for (int64_t i = 0; i < rows; ++i) {
    if (table.listed[i] != table.words[i]) {
      throw InputError(path,
                       "words[" + std::to_string(i) + "]",
                       "is '" + table.listed[i] + "' but row " +
                           std::to_string(i) + " of \"vectors\" is '" +
                           table.words[i] + "'");
    }
  }
}

}  // namespace

ConvertSummary ConvertWordVectorsJson(const std::string& json_path,
                                      const std::string& h5_path,
                                      const std::string& source,
                                      size_t chunk_bytes) {
  JsonStream json(json_path, chunk_bytes);
  if (json.Peek() != JsonStream::Kind::kObject)
    json.Fail("expected a JSON object at the top level");
  Header header;
  Table table;
  json.BeginObject();
  std::string key;
  while (json.NextKey(&key)) {
    if (key == "size") {
      header.size = ReadCount(&json, key);
    } else if (key == "dimensions") {
      header.dimensions = ReadCount(&json, key);
      if (header.dimensions < 1)
        json.Fail("dimensions: expected a positive number");
    } else if (key == "l2NormIndex") {
      header.l2_norm_index = ReadCount(&json, key);
    } else if (key == "wordIndex") {
      header.word_index = ReadCount(&json, key);
    } else if (key == "words") {
      ReadWordList(&json, &table);
    } else if (key == "vectors") {
      if (table.has_vectors) json.Fail("vectors: appears twice");
      ReadVectors(&json, header, &table);
    } else {
      json.SkipValue();  // "precision", "unkVector" (we use the word "unk")
    }
  }
  json.ExpectEnd();
  CheckTable(json_path, header, table);

  const int64_t rows = static_cast<int64_t>(table.words.size());
  CHECK_EQ(static_cast<int64_t>(table.vectors.size()), rows * table.dim);
  Hdf5Writer writer(h5_path);
  writer.WriteStrings("/words", table.words);
  writer.WriteF32("/vectors", {rows, table.dim}, table.vectors.data());
  writer.SetAttribute("/", "source", source);
  writer.Commit();
  return ConvertSummary{rows, table.dim};
}

}  // namespace comand::text
