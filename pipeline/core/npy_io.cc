#include "pipeline/core/npy_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"

namespace comand {
namespace {

struct DTypeInfo {
  DType dtype;
  const char* code;  // numpy's kind+size code without byte order, e.g. "f4"
  const char* name;
  int size;
};

constexpr DTypeInfo kDTypes[] = {
    {DType::kFloat32, "f4", "float32", 4},
    {DType::kFloat64, "f8", "float64", 8},
    {DType::kInt32, "i4", "int32", 4},
    {DType::kInt64, "i8", "int64", 8},
    {DType::kUInt8, "u1", "uint8", 1},
    {DType::kBool, "b1", "bool", 1},
    {DType::kInt16, "i2", "int16", 2},
    {DType::kUInt16, "u2", "uint16", 2},
    {DType::kInt8, "i1", "int8", 1},
};

const DTypeInfo& Info(DType dtype) {
  for (const auto& info : kDTypes) {
    if (info.dtype == dtype) return info;
  }
  LOG(FATAL) << "unknown dtype";
  return kDTypes[0];
}

// A minimal reader of the header's Python dict literal.
struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<int64_t> shape;
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\n,");
  return s.substr(b, e - b + 1);
}

// Returns the text of the value that follows 'key': in the dict.
std::string ValueOf(const std::string& source,
                    const std::string& dict,
                    const std::string& key) {
  const std::string quoted[] = {"'" + key + "'", "\"" + key + "\""};
  size_t pos = std::string::npos;
  for (const auto& q : quoted) {
    pos = dict.find(q);
    if (pos != std::string::npos) {
      pos += q.size();
      break;
    }
  }
  if (pos == std::string::npos)
    throw InputError(source, "header", "missing key '" + key + "'");
  pos = dict.find(':', pos);
  if (pos == std::string::npos)
    throw InputError(source, "header", "malformed entry '" + key + "'");
  ++pos;
  while (pos < dict.size() && dict[pos] == ' ') ++pos;
  if (pos >= dict.size())
    throw InputError(source, "header", "malformed entry '" + key + "'");
  size_t end = pos;
  if (dict[pos] == '(' || dict[pos] == '[') {
    const char close = dict[pos] == '(' ? ')' : ']';
    end = dict.find(close, pos);
    if (end == std::string::npos)
      throw InputError(source, "header", "unterminated '" + key + "'");
    return dict.substr(pos, end - pos + 1);
  }
  if (dict[pos] == '\'' || dict[pos] == '"') {
    end = dict.find(dict[pos], pos + 1);
    if (end == std::string::npos)
      throw InputError(source, "header", "unterminated '" + key + "'");
    return dict.substr(pos, end - pos + 1);
  }
  end = dict.find_first_of(",}", pos);
  return Trim(dict.substr(
      pos, end == std::string::npos ? std::string::npos : end - pos));
}

Header ParseHeader(const std::string& source, const std::string& dict) {
  Header h;
  const std::string descr = ValueOf(source, dict, "descr");
  if (descr.empty() || (descr[0] != '\'' && descr[0] != '"')) {
    throw InputError(
        source, "descr", "structured dtypes are not supported, got " + descr);
  }
  h.descr = descr.substr(1, descr.size() - 2);
  const std::string fortran = ValueOf(source, dict, "fortran_order");
  if (fortran == "True") {
    h.fortran_order = true;
  } else if (fortran != "False") {
    throw InputError(source,
                     "fortran_order",
                     "expected True or False, got '" + fortran + "'");
  }
  const std::string shape = ValueOf(source, dict, "shape");
  if (shape.size() < 2 || shape.front() != '(') {
    throw InputError(source, "shape", "expected a tuple, got '" + shape + "'");
  }
  std::stringstream ss(shape.substr(1, shape.size() - 2));
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = Trim(item);
    if (item.empty()) continue;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(item.c_str(), &end, 10);
    if (end == item.c_str() || *end != '\0' || v < 0 || errno == ERANGE) {
      throw InputError(source, "shape", "bad dimension '" + item + "'");
    }
    h.shape.push_back(v);
  }
  return h;
}

// Splits "<f4" into byte order and code, and resolves the dtype.
DType ResolveDType(const std::string& source,
                   const std::string& descr,
                   bool* big_endian) {
  if (descr.size() < 2)
    throw InputError(source, "descr", "bad dtype '" + descr + "'");
  char order = descr[0];
  std::string code = descr.substr(1);
  if (order != '<' && order != '>' && order != '|' && order != '=') {
    order = '|';
    code = descr;
  }
  if (code == "O" || code[0] == 'O') {
    throw InputError(source,
                     "descr",
                     "object arrays are not supported (dtype '" + descr + "')");
  }
  if (code == "?") code = "b1";
  for (const auto& info : kDTypes) {
    if (code == info.code) {
      *big_endian = order == '>' && info.size > 1;
      return info.dtype;
    }
  }
  throw InputError(source, "descr", "unsupported dtype '" + descr + "'");
}

void SwapBytes(std::vector<uint8_t>* bytes, int size) {
  for (size_t i = 0; i + size <= bytes->size(); i += size) {
    std::reverse(bytes->begin() + i, bytes->begin() + i + size);
  }
}

// Converts Fortran-order data (first index fastest) to C order.
std::vector<uint8_t> FortranToC(const std::vector<uint8_t>& in,
                                const std::vector<int64_t>& shape,
                                int elem) {
  std::vector<uint8_t> out(in.size());
  const size_t rank = shape.size();
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  std::vector<int64_t> index(rank, 0);
  for (int64_t c = 0; c < n; ++c) {
    // index is the multi-index of C-order element c; compute its F offset.
    int64_t f = 0, stride = 1;
    for (size_t d = 0; d < rank; ++d) {
      f += index[d] * stride;
      stride *= shape[d];
    }
    std::memcpy(&out[c * elem], &in[f * elem], elem);
    for (size_t d = rank; d-- > 0;) {
      if (++index[d] < shape[d]) break;
      index[d] = 0;
    }
  }
  return out;
}

template <typename Out>
std::vector<Out> ToFloating(const std::string& path,
                            const NpyArray& a,
                            bool require_finite) {
  std::vector<Out> out(a.NumElements());
  if (a.dtype == DType::kFloat32) {
    const float* p = a.Data<float>();
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<Out>(p[i]);
  } else if (a.dtype == DType::kFloat64) {
    const double* p = a.Data<double>();
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<Out>(p[i]);
  } else {
    throw InputError(
        path,
        "dtype",
        std::string("expected float32 or float64, got ") + DTypeName(a.dtype));
  }
  if (require_finite) {
    for (size_t i = 0; i < out.size(); ++i) {
      if (!std::isfinite(out[i])) {
        throw InputError(
            path,
            "",
            "non-finite value (NaN or inf) at flat index " + std::to_string(i));
      }
    }
  }
  return out;
}

}  // namespace

const char* DTypeName(DType dtype) { return Info(dtype).name; }
int DTypeSize(DType dtype) { return Info(dtype).size; }

std::string ShapeString(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += shape[i] < 0 ? std::string("*") : std::to_string(shape[i]);
  }
  return s + "]";
}

int64_t NpyArray::NumElements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

#define COMAND_NPY_ACCESSOR(T, D)                             \
  template <>                                                 \
  const T* NpyArray::Data<T>() const {                        \
    CHECK(dtype == D) << "npy dtype is " << DTypeName(dtype); \
    return reinterpret_cast<const T*>(bytes.data());          \
  }                                                           \
  template <>                                                 \
  T* NpyArray::MutableData<T>() {                             \
    CHECK(dtype == D) << "npy dtype is " << DTypeName(dtype); \
    return reinterpret_cast<T*>(bytes.data());                \
  }
COMAND_NPY_ACCESSOR(float, DType::kFloat32)
COMAND_NPY_ACCESSOR(double, DType::kFloat64)
COMAND_NPY_ACCESSOR(int32_t, DType::kInt32)
COMAND_NPY_ACCESSOR(int64_t, DType::kInt64)
COMAND_NPY_ACCESSOR(uint8_t, DType::kUInt8)
COMAND_NPY_ACCESSOR(int16_t, DType::kInt16)
COMAND_NPY_ACCESSOR(uint16_t, DType::kUInt16)
COMAND_NPY_ACCESSOR(int8_t, DType::kInt8)
#undef COMAND_NPY_ACCESSOR

NpyArray MakeNpy(DType dtype,
                 const std::vector<int64_t>& shape,
                 const void* data) {
  NpyArray a;
  a.dtype = dtype;
  a.shape = shape;
  a.bytes.assign(a.NumElements() * DTypeSize(dtype), 0);
  if (data != nullptr && !a.bytes.empty())
    std::memcpy(a.bytes.data(), data, a.bytes.size());
  return a;
}

NpyArray ParseNpy(const std::string& source, const std::string& file) {
  static const char kMagic[] = "\x93NUMPY";
  if (file.size() < 10 || file.compare(0, 6, kMagic, 6) != 0) {
    throw InputError(source, "", "not a .npy file (bad magic)");
  }
  const int major = static_cast<uint8_t>(file[6]);
  size_t header_len = 0, header_start = 0;
  if (major == 1) {
    header_len =
        static_cast<uint8_t>(file[8]) | (static_cast<uint8_t>(file[9]) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (file.size() < 12) throw InputError(source, "", "truncated header");
    header_len = 0;
    for (int i = 0; i < 4; ++i)
      header_len |= size_t(static_cast<uint8_t>(file[8 + i])) << (8 * i);
    header_start = 12;
  } else {
    throw InputError(
        source, "", "unsupported .npy format version " + std::to_string(major));
  }
  if (header_start + header_len > file.size())
    throw InputError(source, "", "truncated header");
  const Header h = ParseHeader(source, file.substr(header_start, header_len));
  bool big_endian = false;
  NpyArray a;
  a.dtype = ResolveDType(source, h.descr, &big_endian);
  a.shape = h.shape;
  const int elem = DTypeSize(a.dtype);
  int64_t n = 1;
  for (int64_t d : a.shape) {
    if (d != 0 && n > (int64_t(1) << 40) / d)
      throw InputError(source, "shape", "array too large");
    n *= d;
  }
  const size_t data_start = header_start + header_len;
  const size_t need = static_cast<size_t>(n) * elem;
  const size_t have = file.size() - data_start;
  if (have < need) {
    throw InputError(source,
                     "",
                     "truncated data: shape " + ShapeString(a.shape) + " " +
                         DTypeName(a.dtype) + " needs " + std::to_string(need) +
                         " bytes, file has " + std::to_string(have));
  }
  if (have > need) {
    throw InputError(source,
                     "",
                     "trailing bytes: shape " + ShapeString(a.shape) +
                         " needs " + std::to_string(need) +
                         " bytes, file has " + std::to_string(have));
  }
  a.bytes.assign(file.begin() + data_start, file.end());
  if (big_endian) SwapBytes(&a.bytes, elem);
  if (h.fortran_order && a.shape.size() > 1)
    a.bytes = FortranToC(a.bytes, a.shape, elem);
  if (a.dtype == DType::kBool) {
    for (uint8_t& b : a.bytes) b = b != 0;
  }
  return a;
}

NpyArray ReadNpy(const std::string& path) {
  return ParseNpy(path, ReadFile(path));
}

std::string SerializeNpy(const NpyArray& a) {
  CHECK_EQ(static_cast<int64_t>(a.bytes.size()),
           a.NumElements() * DTypeSize(a.dtype));
  const DTypeInfo& info = Info(a.dtype);
  std::string descr = std::string(info.size == 1 ? "|" : "<") + info.code;
  std::string shape = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) {
    shape += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) shape += ",";
    if (i + 1 < a.shape.size()) shape += " ";
  }
  shape += ")";
  std::string dict = "{'descr': '" + descr +
                     "', 'fortran_order': False, 'shape': " + shape + ", }";
  // numpy pads with spaces so that the data starts on a multiple of 64 bytes
  // and terminates the header with a newline.
  const size_t total = 10 + dict.size() + 1;
  const size_t padded = (total + 63) / 64 * 64;
  dict.append(padded - total, ' ');
  dict += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>((dict.size() >> 8) & 0xff);
  out += dict;
  out.append(reinterpret_cast<const char*>(a.bytes.data()), a.bytes.size());
  return out;
}

void WriteNpy(const std::string& path, const NpyArray& array) {
  WriteFileAtomic(path, SerializeNpy(array));
}

void CheckShape(const std::string& source,
                const std::string& field,
                const std::vector<int64_t>& shape,
                const std::vector<int64_t>& expected) {
  if (expected.empty()) return;
  bool ok = shape.size() == expected.size();
  for (size_t i = 0; ok && i < shape.size(); ++i)
    ok = expected[i] < 0 || expected[i] == shape[i];
  if (!ok) {
    throw InputError(source,
                     field,
                     "expected shape " + ShapeString(expected) + ", got " +
                         ShapeString(shape));
  }
}

std::vector<float> ReadNpyAsFloat(const std::string& path,
                                  const std::vector<int64_t>& expected_shape,
                                  bool require_finite,
                                  std::vector<int64_t>* shape) {
  const NpyArray a = ReadNpy(path);
  CheckShape(path, "", a.shape, expected_shape);
  if (shape) *shape = a.shape;
  return ToFloating<float>(path, a, require_finite);
}

std::vector<double> ReadNpyAsDouble(const std::string& path,
                                    const std::vector<int64_t>& expected_shape,
                                    bool require_finite,
                                    std::vector<int64_t>* shape) {
  const NpyArray a = ReadNpy(path);
  CheckShape(path, "", a.shape, expected_shape);
  if (shape) *shape = a.shape;
  return ToFloating<double>(path, a, require_finite);
}

std::vector<int64_t> ReadNpyAsInt64(const std::string& path,
                                    const std::vector<int64_t>& expected_shape,
                                    std::vector<int64_t>* shape) {
  const NpyArray a = ReadNpy(path);
  CheckShape(path, "", a.shape, expected_shape);
  if (shape) *shape = a.shape;
  std::vector<int64_t> out(a.NumElements());
  for (size_t i = 0; i < out.size(); ++i) {
    switch (a.dtype) {
      case DType::kInt32:
        out[i] = a.Data<int32_t>()[i];
        break;
      case DType::kInt64:
        out[i] = a.Data<int64_t>()[i];
        break;
      case DType::kInt16:
        out[i] = a.Data<int16_t>()[i];
        break;
      case DType::kUInt16:
        out[i] = a.Data<uint16_t>()[i];
        break;
      case DType::kInt8:
        out[i] = a.Data<int8_t>()[i];
        break;
      case DType::kUInt8:
      case DType::kBool:
        out[i] = a.bytes[i];
        break;
      default:
        throw InputError(path,
                         "dtype",
                         std::string("expected an integer dtype, got ") +
                             DTypeName(a.dtype));
    }
  }
  return out;
}

void WriteNpyF32(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const float* data) {
  WriteNpy(path, MakeNpy(DType::kFloat32, shape, data));
}
void WriteNpyF64(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const double* data) {
  WriteNpy(path, MakeNpy(DType::kFloat64, shape, data));
}
void WriteNpyI64(const std::string& path,
                 const std::vector<int64_t>& shape,
                 const int64_t* data) {
  WriteNpy(path, MakeNpy(DType::kInt64, shape, data));
}

}  // namespace comand
