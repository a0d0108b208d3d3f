#include "tests/testing/bad_input_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "pipeline/core/hdf5_io.h"

namespace comand::testing {
namespace fs = std::filesystem;

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& x : items) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "(nothing)" : s;
}

void ExpectRejected(const ProcessResult& r,
                    const std::vector<std::string>& needles,
                    const std::string& out_dir,
                    const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(r.exited) << "killed: " << r.Describe() << "\n" << r.err;
  EXPECT_NE(r.exit_code, 0) << r.err;
  for (const std::string& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos)
        << "stderr lacks '" << n << "':\n"
        << r.err;
  EXPECT_EQ(r.out, "") << "partial output on stdout";
  if (!out_dir.empty()) {
    EXPECT_TRUE(Listing(out_dir).empty())
        << "left in the output folder: " << Join(Listing(out_dir));
  }
}

std::string NpyBytes(const std::string& descr,
                     const std::string& fortran,
                     const std::string& shape,
                     const std::string& data) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + fortran +
                     ", 'shape': " + shape + ", }";
  const size_t total = 10 + dict.size() + 1;
  dict.append((total + 63) / 64 * 64 - total, ' ');
  dict += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>((dict.size() >> 8) & 0xff);
  return out + dict + data;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void WriteTinyEvaluatorWeights(const std::string& path) {
  Hdf5Writer w(path);
  int64_t seed = 1;
  const auto put = [&](const std::string& name,
                       const std::vector<int64_t>& shape) {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    std::vector<float> v(n);
    for (float& x : v) x = 0.3f * std::sin(0.7f * static_cast<float>(seed++));
    w.WriteF32(name, shape, v.data());
  };
  const auto gru = [&](const std::string& g, int64_t h) {
    for (const char* suffix : {"", "_reverse"}) {
      put(g + "gru.weight_ih_l0" + suffix, {3 * h, h});
      put(g + "gru.weight_hh_l0" + suffix, {3 * h, h});
      put(g + "gru.bias_ih_l0" + suffix, {3 * h});
      put(g + "gru.bias_hh_l0" + suffix, {3 * h});
    }
    put(g + "hidden", {2, 1, h});
    put(g + "output_net.0.weight", {h, 2 * h});
    put(g + "output_net.0.bias", {h});
    put(g + "output_net.1.weight", {h});
    put(g + "output_net.1.bias", {h});
    put(g + "output_net.3.weight", {3, h});
    put(g + "output_net.3.bias", {3});
  };
  put("/movement_encoder/main.0.weight", {8, 259, 4});
  put("/movement_encoder/main.0.bias", {8});
  put("/movement_encoder/main.3.weight", {8, 8, 4});
  put("/movement_encoder/main.3.bias", {8});
  put("/movement_encoder/out_net.weight", {8, 8});
  put("/movement_encoder/out_net.bias", {8});
  put("/motion_encoder/input_emb.weight", {6, 8});
  put("/motion_encoder/input_emb.bias", {6});
  gru("/motion_encoder/", 6);
  put("/text_encoder/pos_emb.weight", {4, 15});
  put("/text_encoder/pos_emb.bias", {4});
  put("/text_encoder/input_emb.weight", {5, 4});
  put("/text_encoder/input_emb.bias", {5});
  gru("/text_encoder/", 5);
  w.Commit();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
}

bool HaveTorchPlugin() {
  return fs::exists(BinaryDir() + "/libcomand_torch.so");
}

}  // namespace comand::testing
