#include "pipeline/core/hdf5_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>

#include <glog/logging.h>
#include <hdf5.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/npy_io.h"

namespace comand {
namespace {

// Silences HDF5's own error stack printing once per process: our messages
// name the file and dataset instead (style.md §10). Also keeps HDF5 from
// closing its files at exit: after a failed write (full disk, file size
// limit) H5Fclose fails and leaves a half-closed file behind, on which
// HDF5's atexit clean-up (H5_term_library) segfaults, turning a clean error
// exit into a SIGSEGV. Every writer and reader closes its file itself, so
// nothing is left to flush at exit. This runs before any other HDF5 call:
// H5dont_atexit() only works before the library initialises.
void SilenceHdf5() {
  static const bool done = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// RAII for an hid_t with its close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The system's reason for the last failed HDF5 file operation (its sec2
// driver leaves the errno of the failed open/write/close), or `fallback`.
std::string SystemReason(const char* fallback) {
  return errno != 0 ? std::strerror(errno) : fallback;
}

int64_t Product(const std::vector<int64_t>& shape) {
  return std::accumulate(
      shape.begin(), shape.end(), int64_t{1}, std::multiplies<int64_t>());
}

}  // namespace

// ----------------------------------------------------------------- writer

struct Hdf5Writer::Impl {
  std::string tmp;
  hid_t file = -1;
  bool committed = false;
};

Hdf5Writer::Hdf5Writer(const std::string& path) : impl_(new Impl), path_(path) {
  SilenceHdf5();
  impl_->tmp = TempPathFor(path);
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_obj_track_times(fcpl.get(), false);
  errno = 0;
  impl_->file =
      H5Fcreate(impl_->tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT);
  if (impl_->file < 0) {
    const std::string reason = SystemReason("unwritable folder or full disk?");
    std::remove(impl_->tmp.c_str());
    throw InputError(path, "", "cannot create HDF5 file: " + reason);
  }
}

Hdf5Writer::~Hdf5Writer() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
  if (!impl_->committed) std::remove(impl_->tmp.c_str());
}

void Hdf5Writer::CreateGroup(const std::string& name) {
  CHECK(!impl_->committed);
  if (name.empty() || name == "/") return;
  if (H5Lexists(impl_->file, name.c_str(), H5P_DEFAULT) > 0) return;
  // Parents first, each with time tracking off (the 1.10 C++ API cannot).
  const size_t slash = name.find_last_of('/');
  if (slash != std::string::npos && slash > 0)
    CreateGroup(name.substr(0, slash));
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), false);
  Handle group(
      H5Gcreate2(
          impl_->file, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
      H5Gclose);
  if (!group.ok()) throw InputError(path_, name, "cannot create group");
}

namespace {

void WriteRaw(hid_t file,
              const std::string& path,
              const std::string& name,
              const std::vector<int64_t>& shape,
              hid_t mem_type,
              hid_t file_type,
              const void* data) {
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(dims.empty()
                   ? H5Screate(H5S_SCALAR)
                   : H5Screate_simple(
                         static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), false);
  errno = 0;
  Handle dset(H5Dcreate2(file,
                         name.c_str(),
                         file_type,
                         space.get(),
                         H5P_DEFAULT,
                         dcpl.get(),
                         H5P_DEFAULT),
              H5Dclose);
  if (!dset.ok())
    throw InputError(path,
                     name,
                     "cannot create dataset: " +
                         SystemReason("exists already, or disk full?"));
  if (Product(shape) > 0 &&
      H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    throw InputError(path, name, "write failed: " + SystemReason("disk full?"));
  }
}

}  // namespace

#define COMAND_H5_WRITE(Name, CType, MemType, FileType)                 \
  void Hdf5Writer::Name(const std::string& name,                        \
                        const std::vector<int64_t>& shape,              \
                        const CType* data) {                            \
    CHECK(!impl_->committed);                                           \
    const size_t slash = name.find_last_of('/');                        \
    if (slash != std::string::npos && slash > 0)                        \
      CreateGroup(name.substr(0, slash));                               \
    WriteRaw(impl_->file, path_, name, shape, MemType, FileType, data); \
  }
COMAND_H5_WRITE(WriteF32, float, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE)
COMAND_H5_WRITE(WriteF64, double, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE)
COMAND_H5_WRITE(WriteI32, int32_t, H5T_NATIVE_INT32, H5T_STD_I32LE)
COMAND_H5_WRITE(WriteI64, int64_t, H5T_NATIVE_INT64, H5T_STD_I64LE)
COMAND_H5_WRITE(WriteU8, uint8_t, H5T_NATIVE_UINT8, H5T_STD_U8LE)
#undef COMAND_H5_WRITE

void Hdf5Writer::WriteMatrix(const std::string& name, const RowMatrixXf& m) {
  WriteF32(name, {m.rows(), m.cols()}, m.data());
}
void Hdf5Writer::WriteMatrix(const std::string& name, const RowMatrixXd& m) {
  WriteF64(name, {m.rows(), m.cols()}, m.data());
}
void Hdf5Writer::WriteVector(const std::string& name,
                             const std::vector<int32_t>& v) {
  WriteI32(name, {static_cast<int64_t>(v.size())}, v.data());
}
void Hdf5Writer::WriteVector(const std::string& name,
                             const std::vector<int64_t>& v) {
  WriteI64(name, {static_cast<int64_t>(v.size())}, v.data());
}
void Hdf5Writer::WriteVector(const std::string& name,
                             const std::vector<float>& v) {
  WriteF32(name, {static_cast<int64_t>(v.size())}, v.data());
}
void Hdf5Writer::WriteVector(const std::string& name,
                             const std::vector<double>& v) {
  WriteF64(name, {static_cast<int64_t>(v.size())}, v.data());
}

void Hdf5Writer::WriteStrings(const std::string& name,
                              const std::vector<std::string>& values) {
  CHECK(!impl_->committed);
  const size_t slash = name.find_last_of('/');
  if (slash != std::string::npos && slash > 0)
    CreateGroup(name.substr(0, slash));
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const auto& v : values) ptrs.push_back(v.c_str());
  WriteRaw(impl_->file,
           path_,
           name,
           {static_cast<int64_t>(values.size())},
           type.get(),
           type.get(),
           ptrs.data());
}

void Hdf5Writer::SetAttribute(const std::string& object,
                              const std::string& key,
                              const std::string& value) {
  CHECK(!impl_->committed);
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle obj(H5Oopen(impl_->file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok())
    throw InputError(
        path_, object, "no such object for attribute '" + key + "'");
  if (H5Aexists(obj.get(), key.c_str()) > 0) H5Adelete(obj.get(), key.c_str());
  Handle attr(H5Acreate2(obj.get(),
                         key.c_str(),
                         type.get(),
                         space.get(),
                         H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Aclose);
  const char* ptr = value.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &ptr) < 0) {
    throw InputError(path_, object, "cannot write attribute '" + key + "'");
  }
}

void Hdf5Writer::Commit() {
  CHECK(!impl_->committed);
  errno = 0;
  const herr_t flushed = H5Fflush(impl_->file, H5F_SCOPE_GLOBAL);
  const int flush_errno = errno;
  const herr_t closed = H5Fclose(impl_->file);
  impl_->file = -1;
  if (flushed < 0 || closed < 0) {
    if (flush_errno != 0) errno = flush_errno;
    const std::string reason = SystemReason("disk full?");
    std::remove(impl_->tmp.c_str());
    impl_->committed = true;
    throw InputError(path_, "", "cannot finish HDF5 file: " + reason);
  }
  impl_->committed = true;
  CommitFile(impl_->tmp, path_);
}

// ----------------------------------------------------------------- reader

struct Hdf5Reader::Impl {
  hid_t file = -1;
};

Hdf5Reader::Hdf5Reader(const std::string& path) : impl_(new Impl), path_(path) {
  SilenceHdf5();
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(path, "", "not a readable HDF5 file");
  impl_->file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl_->file < 0) throw InputError(path, "", "cannot open HDF5 file");
}

Hdf5Reader::~Hdf5Reader() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
}

bool Hdf5Reader::Has(const std::string& name) const {
  // H5Lexists needs every parent to exist: walk the path.
  size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, pos);
    if (!prefix.empty() && prefix != "/" &&
        H5Lexists(impl_->file, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (pos == std::string::npos) return true;
  }
}

namespace {

struct OpenDataset {
  hid_t dset = -1, space = -1, type = -1;
  std::vector<int64_t> shape;
  ~OpenDataset() {
    if (type >= 0) H5Tclose(type);
    if (space >= 0) H5Sclose(space);
    if (dset >= 0) H5Dclose(dset);
  }
};

void Open(const Hdf5Reader& r,
          hid_t file,
          const std::string& name,
          OpenDataset* d) {
  if (!r.Has(name)) throw InputError(r.path(), name, "dataset is missing");
  d->dset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d->dset < 0) throw InputError(r.path(), name, "not a dataset");
  d->space = H5Dget_space(d->dset);
  d->type = H5Dget_type(d->dset);
  const int rank = H5Sget_simple_extent_ndims(d->space);
  std::vector<hsize_t> dims(std::max(rank, 0));
  if (rank > 0) H5Sget_simple_extent_dims(d->space, dims.data(), nullptr);
  d->shape.assign(dims.begin(), dims.end());
}

// Reading allocates the whole extent, but a chunked dataset may declare any
// extent (exabytes) while the file stores only the chunks written, the rest
// being fill value. So the bytes read must be backed by stored bytes:
// at most deflate's maximum expansion (1032:1) of them, or kMaxFillBytes for
// a dataset that was never written. Returns the number of elements.
constexpr int64_t kMaxFillBytes = int64_t{64} << 20;
constexpr int64_t kMaxExpansion = 1032;

int64_t CheckBacked(const Hdf5Reader& r,
                    const std::string& name,
                    const OpenDataset& d,
                    int64_t element_bytes) {
  const int64_t kMax = std::numeric_limits<int64_t>::max();
  const int64_t stored = static_cast<int64_t>(H5Dget_storage_size(d.dset));
  const int64_t limit = std::max(
      kMaxFillBytes, std::min(stored, kMax / kMaxExpansion) * kMaxExpansion);
  int64_t count = 1;
  bool too_large = false;
  for (const int64_t dim : d.shape) {
    too_large = too_large || dim < 0 || (dim > 0 && count > kMax / dim);
    if (!too_large) count *= dim;
  }
  if (too_large || count > limit / element_bytes) {
    throw InputError(r.path(),
                     name,
                     "shape " + ShapeString(d.shape) +
                         " is larger than the data the file stores (" +
                         std::to_string(stored) + " bytes): corrupt file?");
  }
  return count;
}

template <typename T>
std::vector<T> ReadTyped(const Hdf5Reader& r,
                         hid_t file,
                         const std::string& name,
                         H5T_class_t want_class,
                         hid_t mem_type,
                         const std::vector<int64_t>& expected,
                         std::vector<int64_t>* shape) {
  OpenDataset d;
  Open(r, file, name, &d);
  const H5T_class_t cls = H5Tget_class(d.type);
  if (cls != want_class) {
    const char* want = want_class == H5T_FLOAT ? "float" : "integer";
    const char* got = cls == H5T_FLOAT     ? "float"
                      : cls == H5T_INTEGER ? "integer"
                      : cls == H5T_STRING  ? "string"
                                           : "other";
    throw InputError(
        r.path(), name, std::string("expected ") + want + " data, got " + got);
  }
  CheckShape(r.path(), name, d.shape, expected);
  if (shape) *shape = d.shape;
  std::vector<T> out(CheckBacked(r, name, d, sizeof(T)));
  if (!out.empty() &&
      H5Dread(d.dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) <
          0) {
    throw InputError(r.path(), name, "read failed (corrupt file?)");
  }
  return out;
}

}  // namespace

std::vector<int64_t> Hdf5Reader::Shape(const std::string& name) const {
  OpenDataset d;
  Open(*this, impl_->file, name, &d);
  return d.shape;
}

std::vector<std::string> Hdf5Reader::List(const std::string& group) const {
  if (group != "/" && !Has(group))
    throw InputError(path_, group, "group is missing");
  Handle g(H5Gopen2(impl_->file, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) throw InputError(path_, group, "not a group");
  std::vector<std::string> names;
  auto callback =
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  };
  H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, callback, &names);
  return names;
}

std::vector<float> Hdf5Reader::ReadF32(const std::string& n,
                                       const std::vector<int64_t>& e,
                                       std::vector<int64_t>* s) const {
  return ReadTyped<float>(
      *this, impl_->file, n, H5T_FLOAT, H5T_NATIVE_FLOAT, e, s);
}
std::vector<double> Hdf5Reader::ReadF64(const std::string& n,
                                        const std::vector<int64_t>& e,
                                        std::vector<int64_t>* s) const {
  return ReadTyped<double>(
      *this, impl_->file, n, H5T_FLOAT, H5T_NATIVE_DOUBLE, e, s);
}
std::vector<int32_t> Hdf5Reader::ReadI32(const std::string& n,
                                         const std::vector<int64_t>& e,
                                         std::vector<int64_t>* s) const {
  return ReadTyped<int32_t>(
      *this, impl_->file, n, H5T_INTEGER, H5T_NATIVE_INT32, e, s);
}
std::vector<int64_t> Hdf5Reader::ReadI64(const std::string& n,
                                         const std::vector<int64_t>& e,
                                         std::vector<int64_t>* s) const {
  return ReadTyped<int64_t>(
      *this, impl_->file, n, H5T_INTEGER, H5T_NATIVE_INT64, e, s);
}
std::vector<uint8_t> Hdf5Reader::ReadU8(const std::string& n,
                                        const std::vector<int64_t>& e,
                                        std::vector<int64_t>* s) const {
  return ReadTyped<uint8_t>(
      *this, impl_->file, n, H5T_INTEGER, H5T_NATIVE_UINT8, e, s);
}

RowMatrixXf Hdf5Reader::ReadMatrixF32(const std::string& name,
                                      int64_t cols) const {
  std::vector<int64_t> shape;
  std::vector<float> v = ReadF32(name, {-1, cols < 0 ? -1 : cols}, &shape);
  return Eigen::Map<RowMatrixXf>(v.data(), shape[0], shape[1]);
}

RowMatrixXd Hdf5Reader::ReadMatrixF64(const std::string& name,
                                      int64_t cols) const {
  std::vector<int64_t> shape;
  std::vector<double> v = ReadF64(name, {-1, cols < 0 ? -1 : cols}, &shape);
  return Eigen::Map<RowMatrixXd>(v.data(), shape[0], shape[1]);
}

std::vector<std::string> Hdf5Reader::ReadStrings(
    const std::string& name) const {
  OpenDataset d;
  Open(*this, impl_->file, name, &d);
  if (H5Tget_class(d.type) != H5T_STRING || !H5Tis_variable_str(d.type)) {
    throw InputError(path_, name, "expected variable-length strings");
  }
  CheckShape(path_, name, d.shape, {-1});
  std::vector<char*> ptrs(CheckBacked(*this, name, d, sizeof(char*)), nullptr);
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), H5T_VARIABLE);
  H5Tset_cset(mem.get(), H5Tget_cset(d.type));
  if (!ptrs.empty() &&
      H5Dread(d.dset, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) <
          0) {
    throw InputError(path_, name, "read failed");
  }
  std::vector<std::string> out;
  out.reserve(ptrs.size());
  for (char* p : ptrs) out.emplace_back(p ? p : "");
  if (!ptrs.empty())
    H5Dvlen_reclaim(mem.get(), d.space, H5P_DEFAULT, ptrs.data());
  return out;
}

bool Hdf5Reader::HasAttribute(const std::string& object,
                              const std::string& key) const {
  if (object != "/" && !Has(object)) return false;
  return H5Aexists_by_name(
             impl_->file, object.c_str(), key.c_str(), H5P_DEFAULT) > 0;
}

std::string Hdf5Reader::ReadAttribute(const std::string& object,
                                      const std::string& key) const {
  if (!HasAttribute(object, key))
    throw InputError(path_, object, "attribute '" + key + "' is missing");
  Handle attr(
      H5Aopen_by_name(
          impl_->file, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InputError(path_, object, "attribute '" + key + "' is not a string");
  // The reads below fill one string: an array attribute would overrun it.
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count != 1) {
    throw InputError(path_,
                     object,
                     "attribute '" + key + "': expected one string, got " +
                         std::to_string(count));
  }
  if (H5Tis_variable_str(type.get())) {
    char* p = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    if (H5Aread(attr.get(), mem.get(), &p) < 0)
      throw InputError(path_, object, "cannot read attribute '" + key + "'");
    std::string out = p ? p : "";
    H5free_memory(p);
    return out;
  }
  std::string out(H5Tget_size(type.get()), '\0');
  H5Aread(attr.get(), type.get(), out.data());
  out.resize(std::strlen(out.c_str()));
  return out;
}

}  // namespace comand
