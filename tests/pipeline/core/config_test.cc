#include "pipeline/core/config.h"

#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

struct ClusterLike {
  int k = 30;
  double tol = 1e-4;
  std::string subset = "all";
  bool flag = false;
  std::vector<int> list;
  void Read(const ConfigNode& n) {
    n.Read("k", &k);
    n.Read("tol", &tol);
    n.Read("subset", &subset);
    n.Read("flag", &flag);
    n.Read("list", &list);
    n.RejectUnknownKeys({"k", "tol", "subset", "flag", "list"});
    CheckGt(n, "k", k, 1);
    CheckOneOf(n, "subset", subset, {"all", "paper_2to4s"});
  }
};

std::string ErrorOf(const std::string& yaml,
                    const std::vector<std::string>& sets = {}) {
  try {
    const Config c = Config::FromString("configs/x.yaml", yaml, sets);
    ClusterLike o;
    o.Read(c.Section("clusters"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, NominalReadsValuesAndGlobals) {
  const Config c = Config::FromString(
      "configs/x.yaml",
      "device: cpu\nthreads: 2\nseed: 7\nclusters:\n  k: 12\n  list: [1, 2]\n");
  EXPECT_EQ(c.global().threads, 2);
  EXPECT_EQ(c.global().seed, 7u);
  EXPECT_EQ(c.name(), "x");
  ClusterLike o;
  o.Read(c.Section("clusters"));
  EXPECT_EQ(o.k, 12);
  EXPECT_EQ(o.tol, 1e-4);  // default kept
  EXPECT_EQ(o.list, (std::vector<int>{1, 2}));
}

TEST(Config, WrongTypeNamesFileLineAndKey) {
  EXPECT_EQ(ErrorOf("seed: 1\nclusters:\n  k: ten\n"),
            "configs/x.yaml:3: clusters.k: cannot parse 'ten' as an integer");
  EXPECT_EQ(ErrorOf("clusters:\n  tol: 1e-3x\n"),
            "configs/x.yaml:2: clusters.tol: cannot parse '1e-3x' as a number");
  EXPECT_EQ(ErrorOf("clusters:\n  flag: yes\n"),
            "configs/x.yaml:2: clusters.flag: cannot parse 'yes' as a boolean "
            "(true/false)");
  EXPECT_EQ(ErrorOf("clusters:\n  k: 2.5\n"),
            "configs/x.yaml:2: clusters.k: cannot parse '2.5' as an integer");
}

TEST(Config, OutOfRangeNamesFileLineAndKey) {
  EXPECT_EQ(ErrorOf("\nclusters:\n  subset: all\n  k: 0\n"),
            "configs/x.yaml:4: clusters.k: must be > 1, got 0");
  EXPECT_EQ(ErrorOf("clusters:\n  subset: some\n"),
            "configs/x.yaml:2: clusters.subset: must be one of all | "
            "paper_2to4s, got 'some'");
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  EXPECT_EQ(ErrorOf("clusters:\n  k: 3\n  n_iinit: 4\n"),
            "configs/x.yaml:3: clusters.n_iinit: unknown key (allowed: k, tol, "
            "subset, flag, list)");
}

TEST(Config, SetGoesThroughTheSameValidation) {
  EXPECT_EQ(ErrorOf("clusters:\n  k: 3\n", {"clusters.k=0"}),
            "--set clusters.k=0: clusters.k: must be > 1, got 0");
  EXPECT_EQ(
      ErrorOf("", {"clusters.k=ten"}),
      "--set clusters.k=ten: clusters.k: cannot parse 'ten' as an integer");
  EXPECT_EQ(ErrorOf("", {"clusters.bogus=1"}).substr(0, 54),
            "--set clusters.bogus=1: clusters.bogus: unknown key (a");
  const Config c = Config::FromString(
      "x.yaml", "clusters:\n  k: 3\n", {"clusters.k=9", "threads=1"});
  ClusterLike o;
  o.Read(c.Section("clusters"));
  EXPECT_EQ(o.k, 9);
  EXPECT_EQ(c.global().threads, 1);
}

TEST(Config, RejectsMalformedSetAndYaml) {
  EXPECT_THROW(Config::FromString("x.yaml", "", {"novalue"}), InputError);
  try {
    Config::FromString("x.yaml", "a:\n  b: [1, 2\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"),
              std::string::npos);
  }
}

TEST(Config, RejectsBadGlobals) {
  try {
    Config::FromString("x.yaml", "threads: -1\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "x.yaml:1: threads: must be >= 0, got -1");
  }
  EXPECT_THROW(Config::FromString("x.yaml", "device: tpu\n"), InputError);
}

TEST(Config, LoadsFileAndReportsMissingFile) {
  const std::string dir = testing::TestDir();
  std::ofstream(dir + "/c.yaml") << "seed: 5\n";
  EXPECT_EQ(Config::Load(dir + "/c.yaml").global().seed, 5u);
  try {
    Config::Load(dir + "/none.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/none.yaml: config file not found");
  }
}

}  // namespace
}  // namespace comand
