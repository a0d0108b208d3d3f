#include "pipeline/core/npy_io.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

std::string RunPython(const std::string& script) {
  const std::string cmd = "/usr/bin/python3 -c \"" + script + "\"";
  return std::system(cmd.c_str()) == 0 ? "ok" : "failed";
}

std::string ExpectInputError(const std::string& path) {
  try {
    ReadNpy(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

TEST(NpyIo, ReadsRealHumanMl3dFeatures) {
  const std::string path =
      testing::SharedPath("data/humanml3d-sample/new_joint_vecs/012314.npy");
  std::vector<int64_t> shape;
  const std::vector<float> v = ReadNpyAsFloat(path, {-1, 263}, true, &shape);
  ASSERT_EQ(shape, (std::vector<int64_t>{170, 263}));
  // golden/README.md: F[0,3] (root height) of the official features is ~0.837.
  EXPECT_NEAR(v[3], 0.837, 0.01);
}

TEST(NpyIo, RoundTripIsByteIdenticalToNumpyFiles) {
  for (const char* rel :
       {"data/humanml3d-sample/new_joints/012314.npy",
        "data/humanml3d-sample/Mean.npy",
        "data/humanml3d-sample/evaluator_std.npy",
        "data/humanml3d-sample/golden/b_step1_uniform_skeleton.npy"}) {
    const std::string path = testing::SharedPath(rel);
    const std::string original = ReadFile(path);
    EXPECT_EQ(SerializeNpy(ParseNpy(path, original)), original) << rel;
  }
}

TEST(NpyIo, NumpyReadsWhatWeWrite) {
  const std::string dir = testing::TestDir();
  std::vector<float> data(2 * 3 * 4);
  for (size_t i = 0; i < data.size(); ++i) data[i] = 0.5f * i - 3;
  WriteNpyF32(dir + "/a.npy", {2, 3, 4}, data.data());
  std::vector<int64_t> ints = {1, -2, 3};
  WriteNpyI64(dir + "/b.npy", {3}, ints.data());
  const std::string script =
      "import numpy as np; a=np.load('" + dir + "/a.npy'); b=np.load('" + dir +
      "/b.npy'); assert a.shape==(2,3,4) and a.dtype==np.float32; "
      "assert a[1,2,3]==0.5*23-3 and a[0,0,1]==-2.5; assert b.dtype==np.int64 "
      "and list(b)==[1,-2,3]";
  EXPECT_EQ(RunPython(script), "ok");
}

TEST(NpyIo, ReadsFortranOrderAndBigEndianCorrectly) {
  const std::string dir = testing::TestDir();
  const std::string script =
      "import numpy as np; a=np.arange(12,dtype='<f8').reshape(3,4)*1.5; "
      "np.save('" +
      dir +
      "/f.npy', np.asfortranarray(a)); "
      "np.save('" +
      dir +
      "/be.npy', a.astype('>f4')); "
      "np.save('" +
      dir +
      "/bi.npy', np.arange(6, dtype='>i4').reshape(2,3)); "
      "np.save('" +
      dir + "/bool.npy', np.array([True, False, True]))";
  ASSERT_EQ(RunPython(script), "ok");
  std::vector<int64_t> shape;
  const auto f = ReadNpyAsDouble(dir + "/f.npy", {3, 4}, true, &shape);
  const auto be = ReadNpyAsDouble(dir + "/be.npy", {3, 4}, true, &shape);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(f[i], 1.5 * i) << i;  // row-major (C) order after reading
    EXPECT_EQ(be[i], 1.5 * i) << i;
  }
  const auto bi = ReadNpyAsInt64(dir + "/bi.npy", {2, 3}, &shape);
  EXPECT_EQ(bi, (std::vector<int64_t>{0, 1, 2, 3, 4, 5}));
  const auto b = ReadNpyAsInt64(dir + "/bool.npy", {3}, &shape);
  EXPECT_EQ(b, (std::vector<int64_t>{1, 0, 1}));
}

TEST(NpyIo, RejectsTruncatedFileNamingIt) {
  const std::string dir = testing::TestDir();
  std::string bytes =
      ReadFile(testing::SharedPath("data/humanml3d-sample/Mean.npy"));
  std::ofstream(dir + "/cut.npy", std::ios::binary)
      << bytes.substr(0, bytes.size() - 7);
  const std::string message = ExpectInputError(dir + "/cut.npy");
  EXPECT_NE(message.find(dir + "/cut.npy"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated data"), std::string::npos) << message;
}

TEST(NpyIo, RejectsObjectDtype) {
  const std::string dir = testing::TestDir();
  ASSERT_EQ(RunPython("import numpy as np; np.save('" + dir +
                      "/o.npy', np.array([1, 'a'], dtype=object))"),
            "ok");
  const std::string message = ExpectInputError(dir + "/o.npy");
  EXPECT_NE(message.find("object arrays are not supported"), std::string::npos)
      << message;
  EXPECT_NE(message.find("o.npy"), std::string::npos) << message;
}

TEST(NpyIo, RejectsBadMagic) {
  const std::string dir = testing::TestDir();
  std::ofstream(dir + "/x.npy", std::ios::binary) << "hello world, not numpy";
  EXPECT_NE(ExpectInputError(dir + "/x.npy").find("bad magic"),
            std::string::npos);
}

TEST(NpyIo, ShapeMismatchNamesFileAndShapes) {
  const std::string path =
      testing::SharedPath("data/humanml3d-sample/new_joints/012314.npy");
  try {
    ReadNpyAsFloat(path, {-1, 263}, false, nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": expected shape [*, 263], got [170, 22, 3]");
  }
}

TEST(NpyIo, RejectsNonFiniteWhenAsked) {
  const std::string dir = testing::TestDir();
  const float v[3] = {1.f, NAN, 2.f};
  WriteNpyF32(dir + "/nan.npy", {3}, v);
  EXPECT_NO_THROW(ReadNpyAsFloat(dir + "/nan.npy", {3}, false, nullptr));
  try {
    ReadNpyAsFloat(dir + "/nan.npy", {3}, true, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flat index 1"), std::string::npos)
        << e.what();
  }
}

TEST(NpyIo, RejectsIntegerDataWhereFloatsAreNeeded) {
  const std::string dir = testing::TestDir();
  const int64_t v[2] = {1, 2};
  WriteNpyI64(dir + "/i.npy", {2}, v);
  try {
    ReadNpyAsFloat(dir + "/i.npy", {}, false, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("expected float32 or float64, got int64"),
        std::string::npos);
  }
}

}  // namespace
}  // namespace comand
