#pragma once
// numpy .npy files (format versions 1.0, 2.0 and 3.0).
//
// Reading accepts little- and big-endian f4/f8/i4/i8/u1/b1 (and i2/u2/i1 as
// integers), C or Fortran order: the array always comes back in C order with
// native (little-endian) bytes. Object dtypes, structured dtypes, truncated
// data and malformed headers are rejected with an InputError naming the file.
// Writing always produces version 1.0, little-endian, C order, exactly as
// numpy.save does, through a temporary file that is renamed into place.

#include <cstdint>
#include <string>
#include <vector>

namespace comand {

enum class DType {
  kFloat32,
  kFloat64,
  kInt32,
  kInt64,
  kUInt8,
  kBool,
  kInt16,
  kUInt16,
  kInt8
};

// numpy's name for a dtype ("float32", "int64", "bool", ...).
const char* DTypeName(DType dtype);
// Bytes per element.
int DTypeSize(DType dtype);
// "[170, 22, 3]".
std::string ShapeString(const std::vector<int64_t>& shape);

// An n-d array in C order with native little-endian bytes. Owns its data.
struct NpyArray {
  DType dtype = DType::kFloat32;
  std::vector<int64_t> shape;
  std::vector<uint8_t> bytes;  // NumElements() * DTypeSize(dtype) bytes

  int64_t NumElements() const;
  // Typed view of the bytes; CHECK-fails when T does not match dtype.
  template <typename T>
  const T* Data() const;
  template <typename T>
  T* MutableData();
};

// Makes an array of the given dtype and shape from `data` (copied), or
// zero-filled when `data` is null.
NpyArray MakeNpy(DType dtype,
                 const std::vector<int64_t>& shape,
                 const void* data = nullptr);

// Parses the bytes of a .npy file. `source` names the file in messages.
NpyArray ParseNpy(const std::string& source, const std::string& file_bytes);
// Reads a .npy file. Throws InputError (naming `path`) on any problem.
NpyArray ReadNpy(const std::string& path);
// Serialises `array` to .npy bytes (version 1.0, '<' byte order, C order).
std::string SerializeNpy(const NpyArray& array);
// Writes `array` to `path` atomically (temporary name, then rename).
void WriteNpy(const std::string& path, const NpyArray& array);

// Reads a float32 or float64 array as float (or double) values, C order.
// `expected_shape` may use -1 for "any size"; an empty vector accepts any
// shape. With `require_finite`, NaN or inf is rejected naming the first
// offending index. The shape found is stored in *shape when non-null.
std::vector<float> ReadNpyAsFloat(const std::string& path,
                                  const std::vector<int64_t>& expected_shape,
                                  bool require_finite,
                                  std::vector<int64_t>* shape);
std::vector<double> ReadNpyAsDouble(const std::string& path,
                                    const std::vector<int64_t>& expected_shape,
                                    bool require_finite,
                                    std::vector<int64_t>* shape);
// Reads an integer array (any integer or bool dtype) as int64 values.
std::vector<int64_t> ReadNpyAsInt64(const std::string& path,
                                    const std::vector<int64_t>& expected_shape,
                                    std::vector<int64_t>* shape);

// Checks `shape` against `expected` (-1 = any) and throws InputError naming
// `source` and `field` with both shapes when they differ.
void CheckShape(const std::string& source,
                const std::string& field,
                const std::vector<int64_t>& shape,
                const std::vector<int64_t>& expected);

// Convenience writers for contiguous C-order data.
void WriteNpyF32(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const float* data);
void WriteNpyF64(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const double* data);
void WriteNpyI64(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const int64_t* data);

}  // namespace comand
