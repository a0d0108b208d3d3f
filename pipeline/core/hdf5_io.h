#pragma once
// Typed HDF5 reading and writing (HDF5 1.10 serial, C++ API behind a pimpl so
// no HDF5 header leaks into ours; style.md §3, §10).
//
// Files are readable by h5py and h5dump. Writers turn off object time
// tracking on the file, group and dataset creation lists, so identical content
// gives identical bytes and hence identical SHA-256 (architecture.md §4).
// A writer writes to "<path>.tmp<pid>" and Commit() renames it onto <path>:
// an uncommitted writer (a killed or failed run) leaves no file under <path>.
//
// Dataset names are absolute paths ("/train/motion"); missing parent groups
// are created. Matrices are row-major: dataset [N, D] row i = item i.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand {

class Hdf5Writer {
 public:
  // Creates (truncates) the temporary file for `path`. Throws InputError.
  explicit Hdf5Writer(const std::string& path);
  ~Hdf5Writer();  // removes the temporary file unless committed
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void CreateGroup(const std::string& name);
  // Datasets of any rank; `shape` product must equal the data size.
  void WriteF32(const std::string& name,
                const std::vector<int64_t>& shape,
                const float* data);
  void WriteF64(const std::string& name,
                const std::vector<int64_t>& shape,
                const double* data);
  void WriteI32(const std::string& name,
                const std::vector<int64_t>& shape,
                const int32_t* data);
  void WriteI64(const std::string& name,
                const std::vector<int64_t>& shape,
                const int64_t* data);
  void WriteU8(const std::string& name,
               const std::vector<int64_t>& shape,
               const uint8_t* data);
  // Convenience for [N, D] row-major matrices and 1-D vectors.
  void WriteMatrix(const std::string& name, const RowMatrixXf& m);
  void WriteMatrix(const std::string& name, const RowMatrixXd& m);
  void WriteVector(const std::string& name, const std::vector<int32_t>& v);
  void WriteVector(const std::string& name, const std::vector<int64_t>& v);
  void WriteVector(const std::string& name, const std::vector<float>& v);
  void WriteVector(const std::string& name, const std::vector<double>& v);
  // A 1-D dataset of variable-length UTF-8 strings.
  void WriteStrings(const std::string& name,
                    const std::vector<std::string>& values);
  // A string attribute on an existing group or dataset ("/" is the root).
  void SetAttribute(const std::string& object,
                    const std::string& key,
                    const std::string& value);

  // Flushes, closes and renames the file into place. Further calls CHECK-fail.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

class Hdf5Reader {
 public:
  // Opens `path` read-only. Throws InputError naming the file.
  explicit Hdf5Reader(const std::string& path);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool Has(const std::string& name) const;
  // Dataset shape; throws InputError if absent.
  std::vector<int64_t> Shape(const std::string& name) const;
  // Names of the direct children of a group, sorted.
  std::vector<std::string> List(const std::string& group) const;

  // Typed reads. The stored type class must match (float vs integer),
  // otherwise InputError "<file>: <dataset>: expected float data, got integer".
  // `expected_shape` uses -1 for any size; empty = any shape. A shape larger
  // than the file can hold (over 1032 times the bytes it stores for the
  // dataset, and over 64 MiB) is rejected before anything is allocated.
  std::vector<float> ReadF32(const std::string& name,
                             const std::vector<int64_t>& expected_shape = {},
                             std::vector<int64_t>* shape = nullptr) const;
  std::vector<double> ReadF64(const std::string& name,
                              const std::vector<int64_t>& expected_shape = {},
                              std::vector<int64_t>* shape = nullptr) const;
  std::vector<int32_t> ReadI32(const std::string& name,
                               const std::vector<int64_t>& expected_shape = {},
                               std::vector<int64_t>* shape = nullptr) const;
  std::vector<int64_t> ReadI64(const std::string& name,
                               const std::vector<int64_t>& expected_shape = {},
                               std::vector<int64_t>* shape = nullptr) const;
  std::vector<uint8_t> ReadU8(const std::string& name,
                              const std::vector<int64_t>& expected_shape = {},
                              std::vector<int64_t>* shape = nullptr) const;
  // [N, expected_cols] matrix (expected_cols < 0: any width; rank must be 2).
  RowMatrixXf ReadMatrixF32(const std::string& name,
                            int64_t expected_cols) const;
  RowMatrixXd ReadMatrixF64(const std::string& name,
                            int64_t expected_cols) const;
  std::vector<std::string> ReadStrings(const std::string& name) const;
  // Throws InputError if the attribute is missing.
  std::string ReadAttribute(const std::string& object,
                            const std::string& key) const;
  bool HasAttribute(const std::string& object, const std::string& key) const;

  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace comand
