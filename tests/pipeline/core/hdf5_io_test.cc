#include "pipeline/core/hdf5_io.h"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

void WriteSample(const std::string& path) {
  Hdf5Writer w(path);
  RowMatrixXf m(2, 3);
  m << 1, 2, 3, 4, 5, 6;  // non-square, non-symmetric (style.md §10)
  w.WriteMatrix("/train/features", m);
  w.WriteVector("/train/motion", std::vector<int32_t>{7, 8});
  w.WriteStrings("/names", {"walk", "kick left"});
  w.SetAttribute("/", "config", "seed: 1");
  w.Commit();
}

TEST(Hdf5Io, RoundTripKeepsRowMajorLayout) {
  const std::string path = testing::TestDir() + "/a.h5";
  WriteSample(path);
  Hdf5Reader r(path);
  const RowMatrixXf m = r.ReadMatrixF32("/train/features", 3);
  EXPECT_EQ(m(0, 1), 2);
  EXPECT_EQ(m.data()[1], 2);
  EXPECT_EQ(m(1, 0), 4);
  EXPECT_EQ(r.ReadI32("/train/motion"), (std::vector<int32_t>{7, 8}));
  EXPECT_EQ(r.ReadStrings("/names"),
            (std::vector<std::string>{"walk", "kick left"}));
  EXPECT_EQ(r.ReadAttribute("/", "config"), "seed: 1");
  EXPECT_EQ(r.List("/"), (std::vector<std::string>{"names", "train"}));
  EXPECT_TRUE(r.Has("/train/motion"));
  EXPECT_FALSE(r.Has("/nope/motion"));
}

TEST(Hdf5Io, IdenticalContentGivesIdenticalBytes) {
  const std::string dir = testing::TestDir();
  WriteSample(dir + "/1.h5");
  // A different second: object time tracking would change the bytes.
  std::system("sleep 1.1");
  WriteSample(dir + "/2.h5");
  EXPECT_EQ(Sha256File(dir + "/1.h5"), Sha256File(dir + "/2.h5"));
}

TEST(Hdf5Io, H5dumpReadsTheFile) {
  const std::string path = testing::TestDir() + "/a.h5";
  WriteSample(path);
  const std::string out = path + ".txt";
  ASSERT_EQ(
      std::system(("h5dump -d /train/features " + path + " > " + out).c_str()),
      0);
  const std::string text = ReadFile(out);
  EXPECT_NE(text.find("H5T_IEEE_F32LE"), std::string::npos);
  EXPECT_NE(text.find("(0,0): 1, 2, 3"), std::string::npos) << text;
}

TEST(Hdf5Io, UncommittedWriterLeavesNothing) {
  const std::string dir = testing::TestDir();
  {
    Hdf5Writer w(dir + "/x.h5");
    w.WriteVector("/v", std::vector<float>{1, 2});
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Hdf5Io, ReaderNamesFileAndDatasetOnMismatch) {
  const std::string path = testing::TestDir() + "/a.h5";
  WriteSample(path);
  Hdf5Reader r(path);
  try {
    r.ReadMatrixF32("/train/features", 263);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": /train/features: expected shape [*, 263], got [2, 3]");
  }
  try {
    r.ReadF32("/train/motion");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": /train/motion: expected float data, got integer");
  }
  try {
    r.ReadF32("/missing");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /missing: dataset is missing");
  }
}

TEST(Hdf5Io, RejectsNonHdf5AndUnwritableFolder) {
  const std::string dir = testing::TestDir();
  EXPECT_THROW(Hdf5Reader(dir + "/none.h5"), InputError);
  EXPECT_THROW(Hdf5Writer(dir + "/no/such/dir/x.h5"), InputError);
}

}  // namespace
}  // namespace comand
