#include "tests/fuzz/hdf5_fuzz_file.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <glog/logging.h>
#include <hdf5.h>

namespace comand::fuzz {
namespace {

constexpr int kMaxObjects = 16;

// Reads the input front to back; past the end every byte is 0.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  bool done() const { return pos_ >= bytes_.size(); }
  uint8_t Next() { return done() ? 0 : static_cast<uint8_t>(bytes_[pos_++]); }
  // `n` bytes, zero-padded at the end of the input.
  std::string Take(size_t n) {
    std::string out = bytes_.substr(std::min(pos_, bytes_.size()), n);
    pos_ += n;
    out.resize(n, '\0');
    return out;
  }

 private:
  const std::string& bytes_;
  size_t pos_ = 0;
};

// Small extents mostly, and now and then one far beyond the file's size.
hsize_t Extent(uint8_t b) {
  static const hsize_t kLarge[] = {9,
                                   100,
                                   1000,
                                   1 << 16,
                                   1 << 20,
                                   1 << 24,
                                   hsize_t{1} << 31,
                                   hsize_t{1} << 32,
                                   hsize_t{1} << 40};
  return b < 224 ? b % 9 : kLarge[(b - 224) % 9];
}

// The file type of type code `code`; the caller closes it.
hid_t FileType(int code, ByteReader* in, size_t* size) {
  switch (code) {
    case 0:
      return H5Tcopy(H5T_IEEE_F32LE);
    case 1:
      return H5Tcopy(H5T_IEEE_F64LE);
    case 2:
      return H5Tcopy(H5T_STD_I32LE);
    case 3:
      return H5Tcopy(H5T_STD_I64LE);
    case 4:
      return H5Tcopy(H5T_STD_U8LE);
    case 5:
      return H5Tcopy(H5T_IEEE_F32BE);
    case 6:
      return H5Tcopy(H5T_STD_I8LE);
    default: {
      const hid_t type = H5Tcopy(H5T_C_S1);
      if (code == 7) {
        H5Tset_size(type, H5T_VARIABLE);
      } else {
        *size = in->Next() % 8 + 1;
        H5Tset_size(type, *size);
      }
      H5Tset_cset(type, in->Next() % 2 ? H5T_CSET_UTF8 : H5T_CSET_ASCII);
      return type;
    }
  }
}

// Writes `count` elements of `type` from the input with `write`.
template <typename Write>
void WriteData(hid_t type, hsize_t count, ByteReader* in, Write write) {
  if (H5Tis_variable_str(type) > 0) {
    std::vector<std::string> texts(count);
    std::vector<const char*> ptrs(count);
    for (hsize_t i = 0; i < count; ++i) {
      texts[i] = in->Take(in->Next() % 8);
      texts[i].resize(std::strlen(texts[i].c_str()));
      ptrs[i] = texts[i].c_str();
    }
    write(ptrs.data());
  } else {
    const std::string bytes = in->Take(count * H5Tget_size(type));
    write(bytes.data());
  }
}

hid_t LinkCreationList() {
  const hid_t list = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(list, 1);
  return list;
}

void AddDataset(hid_t file, const std::string& name, ByteReader* in) {
  size_t fixed_size = 0;
  const hid_t type = FileType(in->Next() % 9, in, &fixed_size);
  const int rank = in->Next() % 4;
  std::vector<hsize_t> dims(rank);
  hsize_t count = 1;
  bool large = false;
  for (hsize_t& d : dims) {
    d = Extent(in->Next());
    large = large || d > 64;
    count = large ? 0 : count * d;
  }
  large = large || count > 4096;
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR)
                                : H5Screate_simple(rank, dims.data(), nullptr);
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  if (large) {
    // Chunked and never written: the file holds the extent, not the data.
    // Chunks of up to 64 Ki elements keep reading the fill value fast.
    const hsize_t side = rank == 1 ? 65536 : rank == 2 ? 256 : 32;
    std::vector<hsize_t> chunk(rank);
    for (int k = 0; k < rank; ++k)
      chunk[k] = std::max<hsize_t>(1, std::min<hsize_t>(dims[k], side));
    H5Pset_chunk(create, rank, chunk.data());
  }
  const hid_t links = LinkCreationList();
  const hid_t dset =
      H5Dcreate2(file, name.c_str(), type, space, links, create, H5P_DEFAULT);
  if (dset >= 0 && !large) {
    WriteData(type, count, in, [&](const void* data) {
      H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    });
  }
  if (dset >= 0) H5Dclose(dset);
  H5Pclose(links);
  H5Pclose(create);
  H5Sclose(space);
  H5Tclose(type);
}

void AddAttribute(hid_t file,
                  const std::string& object,
                  const std::string& key,
                  ByteReader* in) {
  size_t fixed_size = 0;
  const hid_t type = FileType(in->Next() % 9, in, &fixed_size);
  const hsize_t count = in->Next() % 4;  // 0: a scalar attribute
  const hid_t space =
      count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr);
  const hid_t attr = H5Acreate_by_name(file,
                                       object.c_str(),
                                       key.c_str(),
                                       type,
                                       space,
                                       H5P_DEFAULT,
                                       H5P_DEFAULT,
                                       H5P_DEFAULT);
  if (attr >= 0) {
    WriteData(type, std::max<hsize_t>(count, 1), in, [&](const void* data) {
      H5Awrite(attr, type, data);
    });
    H5Aclose(attr);
  }
  H5Sclose(space);
  H5Tclose(type);
}

}  // namespace

void WriteFuzzHdf5(const std::string& path,
                   const std::string& input,
                   const std::vector<std::string>& names,
                   const std::vector<std::string>& keys) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file =
      H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  CHECK_GE(file, 0) << "cannot create " << path;
  ByteReader in(input);
  for (int i = 0; i < kMaxObjects && !in.done(); ++i) {
    const int op = in.Next() % 3;
    const std::string& name = names[in.Next() % names.size()];
    if (op == 0) {
      AddDataset(file, name, &in);
    } else if (op == 1) {
      const std::string& key = keys[in.Next() % keys.size()];
      AddAttribute(file, in.Next() % 2 ? "/" : name, key, &in);
    } else {
      const hid_t links = LinkCreationList();
      const hid_t group =
          H5Gcreate2(file, name.c_str(), links, H5P_DEFAULT, H5P_DEFAULT);
      if (group >= 0) H5Gclose(group);
      H5Pclose(links);
    }
  }
  H5Fclose(file);
}

}  // namespace comand::fuzz
