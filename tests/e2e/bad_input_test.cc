// Bad input end to end (issue #9 item 4): a corpus of broken files and
// configs, written by the tests, through the real `comand` commands. Each
// rejection must exit non-zero by exit() (not by a signal), name the file
// (and the record or key) and the problem on stderr, and leave nothing at
// the output path: no file, no temporary. Ingest skips a broken clip among
// good ones, counts it in its summary, names it in the log and goes on.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "stages/ingest/motion_store.h"
#include "tests/testing/bad_input_files.h"
#include "tests/testing/humanml3d_folder.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

namespace fs = std::filesystem;
using testing::ExpectRejected;
using testing::HaveTorchPlugin;
using testing::Join;
using testing::Listing;
using testing::NpyBytes;
using testing::ProcessResult;
using testing::WriteBytes;

// 12 frames of real joint positions, [12, 22, 3] row-major.
std::vector<float> RealJoints() {
  std::vector<float> j = ReadNpyAsFloat(
      testing::SharedPath("data/humanml3d-sample/new_joints/012314.npy"),
      {},
      true,
      nullptr);
  j.resize(12 * 66);
  return j;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestDir();
    in_ = dir_ + "/in";
    fs::create_directories(in_);
  }
  // A fresh, empty output folder for one case.
  std::string OutDir(const std::string& name) {
    const std::string d = dir_ + "/out_" + name;
    fs::create_directories(d);
    return d;
  }
  std::string In(const std::string& name) const { return in_ + "/" + name; }
  std::string dir_, in_;
};

// Float arrays: features, recover and ik on the same broken .npy corpus.
TEST_F(BadInput, NpyCorpusRejectedByFeaturesRecoverAndIk) {
  const std::vector<float> joints = RealJoints();
  const std::string good =
      SerializeNpy(MakeNpy(DType::kFloat32, {12, 22, 3}, joints.data()));
  WriteBytes(In("cut.npy"), good.substr(0, good.size() / 2));
  WriteBytes(In("cut_header.npy"), good.substr(0, 30));
  WriteBytes(In("not_npy.npy"), "P6 not a numpy file at all\n");
  std::vector<float> nan = joints;
  nan[3 * 66 + 5 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  WriteNpyF32(In("nan.npy"), {12, 22, 3}, nan.data());
  std::vector<int32_t> ints(12 * 66, 1);
  WriteNpy(In("i4.npy"), MakeNpy(DType::kInt32, {12, 22, 3}, ints.data()));
  WriteNpyF32(In("j21.npy"), {12, 21, 3}, joints.data());
  WriteBytes(In("object.npy"), NpyBytes("|O", "False", "(2,)", "xxxxxxxxxxxx"));
  WriteBytes(In("order.npy"),
             NpyBytes("<f4",
                      "Maybe",
                      "(12, 22, 3)",
                      good.substr(good.size() - joints.size() * 4)));
  std::vector<float> wide(12 * 262, 0.5f);
  WriteNpyF32(In("f262.npy"), {12, 262}, wide.data());
  std::vector<float> inf(12 * 263, 0.1f);
  inf[7] = std::numeric_limits<float>::infinity();
  WriteNpyF32(In("inf.npy"), {12, 263}, inf.data());
  // Finite but degenerate: hips at the pelvis (features divide by zero),
  // coordinates that overflow.
  std::vector<float> coincident = joints;
  for (int t = 0; t < 12; ++t) {
    for (int j : {1, 2}) {
      for (int k = 0; k < 3; ++k)
        coincident[t * 66 + j * 3 + k] = coincident[t * 66 + k];
    }
  }
  WriteNpyF32(In("coincident.npy"), {12, 22, 3}, coincident.data());
  std::vector<float> huge = joints;
  for (float& v : huge) v *= 1e30f;
  WriteNpyF32(In("huge_joints.npy"), {12, 22, 3}, huge.data());
  std::vector<float> huge_features(12 * 263, 3e38f);
  WriteNpyF32(In("huge_features.npy"), {12, 263}, huge_features.data());
  WriteBytes(In("half.npy"),
             NpyBytes("<f2", "False", "(2, 263)", std::string(2 * 263 * 2, 0)));

  struct Case {
    std::string command, flag, file;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"features", "--joints", "cut.npy", {"truncated data", "needs 3168"}},
      {"features", "--joints", "cut_header.npy", {"truncated header"}},
      {"features", "--joints", "not_npy.npy", {"not a .npy file"}},
      {"features", "--joints", "nan.npy", {"non-finite value", "index 214"}},
      {"features",
       "--joints",
       "i4.npy",
       {"dtype: expected float32 or float64, got int32"}},
      {"features",
       "--joints",
       "j21.npy",
       {"expected joint positions of shape [T, 22, 3], got [12, 21, 3]"}},
      {"features", "--joints", "object.npy", {"object arrays"}},
      {"features",
       "--joints",
       "order.npy",
       {"fortran_order: expected True or False, got 'Maybe'"}},
      {"features", "--joints", "absent.npy", {"cannot open"}},
      {"features",
       "--joints",
       "coincident.npy",
       {"degenerate input", "the features would not be finite"}},
      {"recover",
       "--features",
       "f262.npy",
       {"expected shape [*, 263], got [12, 262]"}},
      {"recover", "--features", "inf.npy", {"non-finite value", "index 7"}},
      {"recover", "--features", "half.npy", {"unsupported dtype '<f2'"}},
      {"recover", "--features", "cut.npy", {"truncated data"}},
      {"recover",
       "--features",
       "huge_features.npy",
       {"the joint positions would not be finite"}},
      {"ik",
       "--joints",
       "nan.npy",
       {"expected finite positions", "frame 3, joint 5 (right_knee)"}},
      {"ik", "--joints", "i4.npy", {"expected float32 or float64, got int32"}},
      {"ik", "--joints", "cut.npy", {"truncated data"}},
      {"ik", "--joints", "j21.npy", {"got [12, 21, 3]"}},
      {"ik",
       "--joints",
       "huge_joints.npy",
       {"the fitted features would not be finite"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string out_dir = OutDir(std::to_string(n++));
    std::vector<std::string> args = {
        c.command, c.flag, In(c.file), "--out", out_dir + "/out.npy"};
    if (c.command == "ik") {
      args.push_back("--method");
      args.push_back("analytic");
    }
    std::vector<std::string> needles = c.needles;
    needles.insert(needles.begin(), In(c.file) + ": ");
    ExpectRejected(testing::RunComandCaptured(args),
                   needles,
                   out_dir,
                   c.command + " " + c.file);
  }
}

// What the format contract accepts instead of rejecting: float64, Fortran
// order and big-endian arrays read as the same numbers.
TEST_F(BadInput, NpyLayoutsThatAreReadCorrectly) {
  const std::vector<float> joints = RealJoints();
  WriteNpyF32(In("c.npy"), {12, 22, 3}, joints.data());
  const std::vector<double> wide(joints.begin(), joints.end());
  WriteNpyF64(In("f8.npy"), {12, 22, 3}, wide.data());
  // Fortran order: the first index varies fastest in the data.
  std::string fortran(joints.size() * 4, 0), big(joints.size() * 4, 0);
  for (int t = 0; t < 12; ++t) {
    for (int j = 0; j < 22; ++j) {
      for (int k = 0; k < 3; ++k) {
        const size_t c = (t * 22 + j) * 3 + k, f = t + 12 * (j + 22 * k);
        std::memcpy(&fortran[f * 4], &joints[c], 4);
      }
    }
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    const char* p = reinterpret_cast<const char*>(&joints[i]);
    for (int b = 0; b < 4; ++b) big[i * 4 + b] = p[3 - b];
  }
  WriteBytes(In("fortran.npy"),
             NpyBytes("<f4", "True", "(12, 22, 3)", fortran));
  WriteBytes(In("big.npy"), NpyBytes(">f4", "False", "(12, 22, 3)", big));
  const std::string out = OutDir("ok");
  std::string reference;
  for (const char* name : {"c", "f8", "fortran", "big"}) {
    const std::string o = out + "/" + name + "_features.npy";
    const ProcessResult r = testing::RunComandCaptured(
        {"features", "--joints", In(std::string(name) + ".npy"), "--out", o});
    ASSERT_TRUE(r.exited && r.exit_code == 0) << name << ": " << r.err;
    const std::string bytes = ReadFile(o);
    if (reference.empty()) reference = bytes;
    EXPECT_EQ(bytes, reference) << name << " reads other numbers than C order";
  }
  EXPECT_EQ(reference.size(), 128u + 11 * 263 * 4);
}

// Malformed BVH through `comand bvh`: the file, its line and the problem.
TEST_F(BadInput, BvhCorpusRejected) {
  const std::string head =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 3 Xposition Yposition Zposition\n"
      "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\n";
  std::ofstream(In("truncated.bvh"))
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition "
         "Yposition Zposition Zrotation Xrotation Yrotation\n  JOINT Spine\n"
         "  {\n    OFFSET 0 10\n";
  std::ofstream(In("word.bvh"))
      << head << "Frames: 2\nFrame Time: 0.033333\n0 0 0\n0 abc 0\n";
  std::ofstream(In("short_row.bvh"))
      << head << "Frames: 2\nFrame Time: 0.033333\n0 0 0\n0 0\n";
  std::ofstream(In("count.bvh"))
      << head << "Frames: 3\nFrame Time: 0.033333\n0 0 0\n0 0 0\n";
  std::ofstream(In("channels.bvh"))
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 7 Xposition\n";
  std::ofstream(In("no_time.bvh"))
      << head << "Frames: 2\nFrame Time: 0\n0 0 0\n0 0 0\n";
  std::ofstream(In("unmapped.bvh"))
      << head << "Frames: 2\nFrame Time: 0.033333\n0 0 0\n0 0 0\n";
  // A real clip whose gzip stream ends early (ReadFile would decompress).
  const std::string gz = testing::ReadBytes(testing::SharedPath(
      "data/bandai/dataset-1/data/dataset-1_walk_normal_001.bvh.gz"));
  WriteBytes(In("cut.bvh.gz"), gz.substr(0, gz.size() / 2));
  struct Case {
    std::string file;
    std::vector<std::string> needles;  // after "<file>"
    std::vector<std::string> extra_args = {};
  };
  const std::vector<Case> cases = {
      {"truncated.bvh",
       {":8: joint Spine: OFFSET: expected a finite number, got end of file"}},
      {"word.bvh",
       {":15: frame 1: value 1 (Hips Yposition): expected a finite number, "
        "got 'abc'"}},
      {"short_row.bvh", {":15: frame 1: expected 3 values, got 2"}},
      {"count.bvh", {":12: Frames: header says 3 frames, file has 2"}},
      {"channels.bvh", {":5: joint Hips: CHANNELS: expected a channel count"}},
      {"no_time.bvh",
       {":13: Frame Time: expected seconds per frame > 0, got '0'"}},
      {"unmapped.bvh",
       {": joint mapping bandai: left_hip: no BVH joint named"}},
      {"cut.bvh.gz", {": truncated gzip stream"}},
      {"absent.bvh", {": cannot open"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string out_dir = OutDir(std::to_string(n++));
    std::vector<std::string> needles;
    for (const auto& s : c.needles) needles.push_back(In(c.file) + s);
    ExpectRejected(
        testing::RunComandCaptured(
            {"bvh", "--in", In(c.file), "--out", out_dir + "/o.npy"}),
        needles,
        out_dir,
        "bvh " + c.file);
  }
  // Bad options of a good file name the flag.
  const std::string out_dir = OutDir("options");
  const std::string clip = testing::SharedPath(
      "data/bandai/dataset-1/data/dataset-1_walk_normal_001.bvh.gz");
  ExpectRejected(testing::RunComandCaptured({"bvh",
                                             "--in",
                                             clip,
                                             "--out",
                                             out_dir + "/o.npy",
                                             "--mapping",
                                             "mixamo"}),
                 {"unknown joint mapping 'mixamo'"},
                 out_dir,
                 "bvh --mapping");
  ExpectRejected(
      testing::RunComandCaptured(
          {"bvh", "--in", clip, "--out", out_dir + "/o.npy", "--scale", "-1"}),
      {"scale", "must be a finite number > 0, got -1"},
      out_dir,
      "bvh --scale");
}

// `comand metrics`: rejected embeddings print no JSON.
TEST_F(BadInput, MetricsRejectsBadEmbeddings) {
  std::vector<float> t(64 * 8), m(64 * 8);
  for (size_t i = 0; i < t.size(); ++i) {
    t[i] = std::sin(0.37f * i);
    m[i] = t[i] + 0.05f * std::cos(1.3f * i);
  }
  WriteNpyF32(In("t.npy"), {64, 8}, t.data());
  WriteNpyF32(In("m.npy"), {64, 8}, m.data());
  std::vector<float> nan = m;
  nan[5 * 8 + 3] = std::numeric_limits<float>::quiet_NaN();
  WriteNpyF32(In("nan.npy"), {64, 8}, nan.data());
  WriteNpyF32(In("m7.npy"), {64, 7}, m.data());
  WriteNpyF32(In("t16.npy"), {16, 8}, t.data());
  WriteNpyF32(In("t3d.npy"), {64, 2, 4}, t.data());
  WriteNpyF32(In("g1.npy"), {1, 8}, m.data());
  std::vector<int32_t> ints(64 * 8, 1);
  WriteNpy(In("ti.npy"), MakeNpy(DType::kInt32, {64, 8}, ints.data()));
  const std::string good = ReadFile(In("t.npy"));
  WriteBytes(In("cut.npy"), good.substr(0, good.size() - 100));
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {{"--text", In("t.npy"), "--motion", In("nan.npy")},
       {In("nan.npy") + ": non-finite value (NaN or inf) at row 5, column 3"}},
      {{"--text", In("t.npy"), "--motion", In("m7.npy")},
       {In("m7.npy") + ": expected the shape of --text", "got [64, 7]"}},
      {{"--text", In("t16.npy"), "--motion", In("t16.npy")},
       {In("t16.npy") + ": R-precision needs at least 32 rows"}},
      {{"--text", In("ti.npy"), "--motion", In("m.npy")},
       {In("ti.npy") + ": dtype: expected float32 or float64, got int32"}},
      {{"--text", In("t3d.npy"), "--motion", In("m.npy")},
       {In("t3d.npy") + ": expected embeddings of shape [N, D]"}},
      {{"--text", In("t.npy"), "--motion", In("m.npy"), "--gt", In("g1.npy")},
       {In("g1.npy") + ": FID and Diversity need at least 2 rows"}},
      {{"--text", In("cut.npy"), "--motion", In("m.npy")},
       {In("cut.npy") + ": truncated data"}},
      {{"--text",
        In("t.npy"),
        "--motion",
        In("m.npy"),
        "--gt",
        In("m.npy"),
        "--diversity-times",
        "1000"},
       {"--diversity-times: cannot draw 1000 Diversity pairs from 64 rows"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"metrics"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    ExpectRejected(
        testing::RunComandCaptured(args), c.needles, "", c.needles[0]);
  }
  // The good pair prints its JSON.
  const ProcessResult ok = testing::RunComandCaptured(
      {"metrics", "--text", In("t.npy"), "--motion", In("m.npy")});
  ASSERT_TRUE(ok.exited && ok.exit_code == 0) << ok.err;
  EXPECT_EQ(Json::parse(ok.out)["n_rows"], 64);
}

// Configs and flags of `comand run` and `comand status`: every error names
// the file and line (or the flag) and the key, and nothing runs: the work
// directory is not even created.
TEST_F(BadInput, ConfigAndFlagErrorsRunNothing) {
  const std::string smoke =
      ReadFile(testing::SourceDir() + "/configs/smoke.yaml");
  // smoke.yaml with `from` (text of one line) replaced by `to`.
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string yaml = smoke;
    const size_t at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
    return yaml;
  };
  const std::string stride = "train_stride: 5";  // smoke.yaml line 16
  struct Case {
    std::string name, yaml;
    std::vector<std::string> flags;
    std::vector<std::string> needles;  // "@" stands for the config path
  };
  const std::vector<Case> cases = {
      {"unknown_key",
       edited(stride, "train_strid: 5"),
       {},
       {"@:16: windows.train_strid: unknown key (allowed: train_stride)"}},
      {"wrong_type",
       edited(stride, "train_stride: five"),
       {},
       {"@:16: windows.train_stride: cannot parse 'five' as an integer"}},
      {"list_for_int",
       edited(stride, "train_stride: [1, 2]"),
       {},
       {"@:16: windows.train_stride: cannot parse '[1, 2]' as an integer"}},
      {"out_of_range",
       edited(stride, "train_stride: 0"),
       {},
       {"@:16: windows.train_stride: must be > 0, got 0"}},
      {"negative_threads",
       edited("threads: 0", "threads: -3"),
       {},
       {"@:4: threads: must be >= 0, got -3"}},
      {"unknown_section",
       edited("windows:", "window:"),
       {},
       {"@:15: window: unknown key"}},
      {"section_scalar",
       edited("windows:", "windows: 5\nold_windows:"),
       {},
       {"@:15: windows: expected a section (mapping), got '5'"}},
      {"yaml_syntax", smoke + "pae: [1, 2\n", {}, {"@:", "YAML syntax error"}},
      {"set_type",
       smoke,
       {"--set", "clusters.k=ten"},
       {"--set clusters.k=ten: clusters.k: cannot parse 'ten' as an integer"}},
      {"set_range",
       smoke,
       {"--set", "clusters.k=1"},
       {"--set clusters.k=1: clusters.k: must be > 1, got 1"}},
      {"set_unknown",
       smoke,
       {"--set", "clusters.kk=3"},
       {"--set clusters.kk=3: clusters.kk: unknown key (allowed: k,"}},
      {"set_malformed",
       smoke,
       {"--set", "clusters.k"},
       {"--set clusters.k: expected key=value"}},
      {"until_unknown",
       smoke,
       {"--until", "ingestion"},
       {"--until: unknown stage 'ingestion' (stages: ingest, windows, pae"}},
      {"force_unknown",
       smoke,
       {"--force", "cluster"},
       {"--force: unknown stage 'cluster' (stages: ingest"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string config = dir_ + "/" + c.name + ".yaml";
    std::ofstream(config) << c.yaml;
    std::vector<std::string> needles;
    for (std::string n : c.needles) {
      if (n[0] == '@') n = config + n.substr(1);
      needles.push_back(n);
    }
    const std::string work = dir_ + "/work_" + c.name;
    std::vector<std::string> run = {"-q", "run", config, "--workdir", work};
    if (c.flags.empty() || c.flags[0] == "--set") {
      run.push_back("--until");
      run.push_back("ingest");
    }
    run.insert(run.end(), c.flags.begin(), c.flags.end());
    ExpectRejected(testing::RunComandCaptured(run), needles, "", "run");
    EXPECT_FALSE(fs::exists(work)) << Join(Listing(work));
    if (!c.flags.empty() && c.flags[0] != "--set") continue;  // run only
    std::vector<std::string> status = {"status", config, "--workdir", work};
    status.insert(status.end(), c.flags.begin(), c.flags.end());
    ExpectRejected(testing::RunComandCaptured(status), needles, "", "status");
    EXPECT_FALSE(fs::exists(work));
  }
  ExpectRejected(testing::RunComandCaptured(
                     {"run", dir_ + "/absent.yaml", "--workdir", dir_ + "/w"}),
                 {dir_ + "/absent.yaml: config file not found"},
                 "",
                 "missing config");
  EXPECT_FALSE(fs::exists(dir_ + "/w"));
}

// The config of an ingest-only run on a data folder.
std::string IngestConfig(const std::string& source, const std::string& root) {
  return "seed: 1\nthreads: 2\ningest:\n  source: " + source +
         "\n  root: " + root + "\n";
}

// A HumanML3D folder with broken clips among good ones: ingest skips each,
// counts it by reason, names it in the log and in the summary, and the
// graph goes on; past ingest.max_skipped_fraction the run fails, writing
// nothing.
TEST_F(BadInput, HumanMl3dIngestSkipsBrokenClipsAndGoesOn) {
  const std::string root = dir_ + "/hml";
  testing::HumanMl3dFolderOptions options;
  options.motions = 6;  // 000002 carries a malformed caption line
  testing::WriteHumanMl3dFolder(root, options);
  const std::string vecs = root + "/new_joint_vecs/", texts = root + "/texts/";
  std::vector<int64_t> shape;
  const std::vector<float> f3 =
      ReadNpyAsFloat(vecs + "000003.npy", {-1, 263}, true, &shape);
  const int64_t rows = shape[0];
  // Broken: truncated, 262 columns, int32, NaN, only malformed captions.
  const std::string bytes = ReadFile(vecs + "000003.npy");
  WriteBytes(vecs + "bad_cut.npy", bytes.substr(0, bytes.size() / 3));
  WriteNpyF32(vecs + "bad_262.npy", {rows, 262}, f3.data());
  std::vector<int32_t> ints(rows * 263, 1);
  WriteNpy(vecs + "bad_i4.npy",
           MakeNpy(DType::kInt32, {rows, 263}, ints.data()));
  std::vector<float> nan = f3;
  nan[10 * 263 + 4] = std::numeric_limits<float>::quiet_NaN();
  WriteNpyF32(vecs + "bad_nan.npy", {rows, 263}, nan.data());
  WriteNpyF32(vecs + "bad_caps.npy", {rows, 263}, f3.data());
  // Good in other layouts: float64 and Fortran order.
  const std::vector<double> wide(f3.begin(), f3.end());
  WriteNpyF64(vecs + "ok_f8.npy", {rows, 263}, wide.data());
  std::string fortran(f3.size() * 4, 0);
  for (int64_t t = 0; t < rows; ++t) {
    for (int64_t d = 0; d < 263; ++d)
      std::memcpy(&fortran[(t + rows * d) * 4], &f3[t * 263 + d], 4);
  }
  WriteBytes(
      vecs + "ok_fortran.npy",
      NpyBytes("<f4", "True", "(" + std::to_string(rows) + ", 263)", fortran));
  const std::string caption = "a person waves.#a/DET person/NOUN wave/VERB";
  for (const char* name :
       {"bad_cut", "bad_262", "bad_i4", "bad_nan", "ok_f8", "ok_fortran"})
    std::ofstream(texts + name + ".txt") << caption << "#0.0#0.0\n";
  std::ofstream(texts + "bad_caps.txt") << "no fields here\n"
                                        << caption << "#0.0\n";
  // Malformed caption lines beside a good one: reported, the clip kept.
  std::ofstream(texts + "000003.txt", std::ios::app)
      << "a turn.#a/DET turn/NOUN#x#1.0\n"
      << "a man#man#0.0#0.0\n"
      << "late.#late/ADV#0.0#-1\n";
  std::ofstream(root + "/test.txt", std::ios::app)
      << "bad_cut\nbad_262\nbad_i4\nbad_nan\nbad_caps\nok_f8\nok_fortran\n";

  const std::string config = dir_ + "/hml.yaml";
  std::ofstream(config) << IngestConfig("humanml3d", root);
  const std::string work = dir_ + "/work";
  const ProcessResult r = testing::RunComandCaptured(
      {"run", config, "--workdir", work, "--until", "windows"});
  ASSERT_TRUE(r.exited && r.exit_code == 0) << r.Describe() << "\n" << r.err;
  const Json summary = ReadJson(work + "/ingest/stage.json")["summary"];
  EXPECT_EQ(summary["inputs"], 13);
  EXPECT_EQ(summary["num_skipped"], 5);
  EXPECT_EQ(summary["skipped"],
            Json::parse(R"({"bad_input": 3, "nan": 1, "no_captions": 1})"));
  EXPECT_EQ(summary["caption_errors"], 4);  // 000002: 1, 000003: 3
  const std::string examples = summary["skipped_examples"].dump();
  const std::vector<std::pair<std::string, std::string>> skipped = {
      {vecs + "bad_cut.npy", "truncated data"},
      {vecs + "bad_262.npy",
       "expected shape [*, 263], got [" + std::to_string(rows) + ", 262]"},
      {vecs + "bad_i4.npy", "expected float32 or float64, got int32"},
      {vecs + "bad_nan.npy", "features contain NaN or inf"},
      {texts + "bad_caps.txt", "no usable caption"},
  };
  for (const auto& [file, problem] : skipped) {
    const std::string line = file + ": " + problem;
    EXPECT_NE(examples.find(file), std::string::npos) << line;
    EXPECT_NE(r.err.find("skipping " + file), std::string::npos) << line;
    EXPECT_NE(r.err.find(problem), std::string::npos) << line;
  }
  for (const std::string& line :
       {texts + "000002.txt:2: expected 4 '#'-separated fields, got 1",
        texts + "000003.txt:2: start: expected a number of seconds, got 'x'",
        texts + "000003.txt:3: tokens: token 1 'man' has no '/'",
        texts + "000003.txt:4: end: expected a finite number of seconds >= "
                "0, got '-1'"})
    EXPECT_NE(r.err.find(line), std::string::npos) << line << "\n" << r.err;
  // The float64 and Fortran-order clips hold 000003's numbers.
  const stages::MotionStore store =
      stages::ReadMotionStore(work + "/ingest/motions.h5");
  const auto features = [&](const std::string& name) {
    for (const auto& m : store.motions) {
      if (m.name == name) return RowMatrixXf(m.features);
    }
    ADD_FAILURE() << name << " not ingested";
    return RowMatrixXf();
  };
  EXPECT_EQ(features("ok_f8"), features("000003"));
  EXPECT_EQ(features("ok_fortran"), features("000003"));
  // ... and the graph went on.
  EXPECT_TRUE(fs::exists(work + "/windows/stage.json"));

  // Past the allowed fraction: the run fails naming the folder and the
  // option, and leaves no store, no stage.json, no temporary file.
  const std::string strict = dir_ + "/strict";
  const ProcessResult s =
      testing::RunComandCaptured({"run",
                                  config,
                                  "--workdir",
                                  strict,
                                  "--set",
                                  "ingest.max_skipped_fraction=0.2"});
  ExpectRejected(s,
                 {root + ": ingest: 5 of 13 inputs skipped, more than "
                         "ingest.max_skipped_fraction = 0.2"},
                 "",
                 "max_skipped_fraction");
  for (const std::string& f : Listing(strict))
    EXPECT_TRUE(fs::is_directory(strict + "/" + f)) << "left behind: " << f;
}

// A BVH folder with broken clips among real ones: each is skipped, named
// with its line, and counted; the good clips are ingested.
TEST_F(BadInput, BvhIngestSkipsBrokenClips) {
  const std::string root = dir_ + "/bvh";
  fs::create_directories(root + "/good");
  const std::string data = testing::SharedPath("data/bandai/dataset-1/data");
  for (const char* stem : {"dataset-1_walk_normal_001",
                           "dataset-1_bow_active_001",
                           "dataset-1_bow_angry_001",
                           "dataset-1_walk_active_001"}) {
    for (const char* ext : {".bvh.gz", ".json"}) {
      fs::copy_file(data + "/" + stem + ext,
                    root + "/good/" + stem + ext,
                    fs::copy_options::overwrite_existing);
    }
  }
  const std::string real =
      testing::ReadBytes(root + "/good/dataset-1_walk_normal_001.bvh.gz");
  std::ofstream(root + "/cut_hierarchy.bvh")
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition";
  WriteBytes(root + "/cut_stream.bvh.gz", real.substr(0, real.size() / 2));
  // A real clip with one word among its numbers.
  std::string text =
      ReadFile(data + "/dataset-1_bow_active_001.bvh.gz");  // decompressed
  const size_t motion = text.find("Frame Time:");
  const size_t row = text.find('\n', motion) + 1;
  text.replace(row, text.find(' ', row) - row, "oops");
  std::ofstream(root + "/word.bvh") << text;

  const std::string config = dir_ + "/bvh.yaml";
  std::ofstream(config) << IngestConfig("bvh", root);
  const std::string work = dir_ + "/work";
  const ProcessResult r = testing::RunComandCaptured(
      {"run", config, "--workdir", work, "--until", "ingest"});
  ASSERT_TRUE(r.exited && r.exit_code == 0) << r.Describe() << "\n" << r.err;
  const Json summary = ReadJson(work + "/ingest/stage.json")["summary"];
  EXPECT_EQ(summary["inputs"], 7);
  EXPECT_EQ(summary["num_skipped"], 3);
  EXPECT_EQ(summary["skipped"]["bad_input"], 3);
  const std::string examples = summary["skipped_examples"].dump();
  const int line =
      static_cast<int>(std::count(text.begin(), text.begin() + row, '\n') + 1);
  for (const std::string& needle :
       {root + "/cut_hierarchy.bvh:5: joint Hips: unknown channel end of file",
        root + "/cut_stream.bvh.gz: truncated gzip stream",
        root + "/word.bvh:" + std::to_string(line) +
            ": frame 0: value 0 (joint_Root Xposition): expected a finite "
            "number, got 'oops'"}) {
    EXPECT_NE(r.err.find("skipping " + needle), std::string::npos)
        << needle << "\n"
        << r.err;
    EXPECT_NE(examples.find(needle), std::string::npos) << needle;
  }
  EXPECT_GE(summary["motions"].get<int>(), 4);
}

// `comand compose` on a work directory that holds only a cluster table: the
// timeline errors come before any model loads (the parser's own cases are
// tests/stages/matching/timeline_test.cc; unknown names, overlap of blanks and
// an empty action are tests/e2e/synthesis_test.cc).
TEST_F(BadInput, ComposeRejectsBadTimelinesBeforeLoadingModels) {
  if (!HaveTorchPlugin()) GTEST_SKIP() << "no libtorch plugin in this build";
  const std::string run = dir_ + "/run";
  fs::create_directories(run + "/clusters");
  std::ofstream(run + "/clusters/report.json")
      << R"({"k": 3, "clusters": [{"id": 0, "name": "walk"},)"
      << R"( {"id": 1, "name": "walk"}, {"id": 2, "name": "kick"}]})";
  struct Case {
    std::string spec, problem;
  };
  const std::vector<Case> cases = {
      {"walk@0-2",
       "item 1 'walk@0-2': ambiguous cluster name 'walk': clusters 0, 1 "
       "share it; write cluster:ID"},
      {"kick@0.2-0.4",
       "item 1 'kick@0.2-0.4': rounds to zero length: START and END both "
       "round to 0 s"},
      {"kick@0-2,cluster:0@1-3",
       "item 2 'cluster:0@1-3': overlaps item 1 'kick@0-2'"},
      {"jump@0-2",
       "item 1 'jump@0-2': unknown action 'jump': not blank, cluster:ID, a "
       "quoted text or a cluster name; the cluster names are 'walk', 'walk', "
       "'kick'"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string out = OutDir(std::to_string(n++));
    ExpectRejected(testing::RunComandCaptured({"compose",
                                               "--run",
                                               run,
                                               "--timeline",
                                               c.spec,
                                               "--out",
                                               out + "/o.npy"}),
                   {"--timeline '" + c.spec + "': " + c.problem},
                   out,
                   c.spec);
  }
  // A malformed cluster table names its file and record.
  std::ofstream(run + "/clusters/report.json")
      << R"({"clusters": [{"id": 0, "name": "walk"}, {"id": 1}]})";
  const std::string out = OutDir("table");
  ExpectRejected(
      testing::RunComandCaptured({"compose",
                                  "--run",
                                  run,
                                  "--timeline",
                                  "walk@0-1",
                                  "--out",
                                  out + "/o.bvh"}),
      {run + "/clusters/report.json: clusters[1].name: expected a string"},
      out,
      "report.json");
}

// `comand embed`: a file that is not a weights file, and text inputs that
// fail after the motion side was computed: neither writes any output.
TEST_F(BadInput, EmbedWritesNothingOnError) {
  if (!HaveTorchPlugin()) GTEST_SKIP() << "no libtorch plugin in this build";
  testing::WriteTinyEvaluatorWeights(In("w.h5"));
  std::vector<float> motions(3 * 8 * 263), words(3 * 5 * 4), pos(3 * 5 * 15);
  for (size_t i = 0; i < motions.size(); ++i) motions[i] = std::sin(0.1f * i);
  for (size_t i = 0; i < words.size(); ++i) words[i] = std::cos(0.3f * i);
  for (size_t i = 0; i < pos.size(); i += 7) pos[i] = 1;
  WriteNpyF32(In("motions.npy"), {3, 8, 263}, motions.data());
  WriteNpyF32(In("words.npy"), {3, 5, 4}, words.data());
  WriteNpyF32(In("pos.npy"), {3, 5, 15}, pos.data());
  const std::vector<int64_t> m_lens = {4, 8, 8}, caps = {3, 5, 2},
                             bad_caps = {3, 9, 2};
  WriteNpyI64(In("m_lens.npy"), {3}, m_lens.data());
  WriteNpyI64(In("caps.npy"), {3}, caps.data());
  WriteNpyI64(In("bad_caps.npy"), {3}, bad_caps.data());
  std::ofstream(In("not_weights.h5")) << "weights? no\n";
  const auto embed = [&](const std::string& weights,
                         const std::string& caps_file,
                         const std::string& out) {
    return testing::RunComandCaptured({"embed",
                                       "--weights",
                                       In(weights),
                                       "--motions",
                                       In("motions.npy"),
                                       "--m-lens",
                                       In("m_lens.npy"),
                                       "--motion-out",
                                       out + "/motion.npy",
                                       "--words",
                                       In("words.npy"),
                                       "--pos",
                                       In("pos.npy"),
                                       "--cap-lens",
                                       In(caps_file),
                                       "--text-out",
                                       out + "/text.npy",
                                       "--threads",
                                       "1"});
  };
  std::string out = OutDir("not_weights");
  ExpectRejected(embed("not_weights.h5", "caps.npy", out),
                 {In("not_weights.h5") + ": not a readable HDF5 file"},
                 out,
                 "not a weights file");
  // The motion side is valid, the caption lengths are not.
  out = OutDir("bad_caps");
  ExpectRejected(
      embed("w.h5", "bad_caps.npy", out),
      {In("bad_caps.npy") + ": row 1: caption length 9 is out of range [1, 5]"},
      out,
      "caption lengths");
  // Good inputs write both embeddings.
  out = OutDir("good");
  const ProcessResult ok = embed("w.h5", "caps.npy", out);
  ASSERT_TRUE(ok.exited && ok.exit_code == 0) << ok.err;
  std::vector<int64_t> shape;
  ReadNpyAsFloat(out + "/motion.npy", {3, 3}, true, &shape);
  ReadNpyAsFloat(out + "/text.npy", {3, 3}, true, &shape);
  EXPECT_EQ(Listing(out), (std::vector<std::string>{"motion.npy", "text.npy"}));
}

// The helper behind every check here tells a signal from an exit status
// and keeps the two streams apart.
TEST(RunCaptured, DistinguishesSignalsFromExitStatus) {
  const ProcessResult killed = testing::RunCaptured(
      {"/bin/sh", "-c", "echo out; echo err >&2; kill -SEGV $$"});
  EXPECT_FALSE(killed.exited);
  EXPECT_EQ(killed.signal, 11) << killed.Describe();
  EXPECT_EQ(killed.out, "out\n");
  EXPECT_EQ(killed.err, "err\n");
  const ProcessResult failed =
      testing::RunCaptured({"/bin/sh", "-c", "echo e >&2; exit 3"});
  EXPECT_TRUE(failed.exited);
  EXPECT_EQ(failed.exit_code, 3);
  EXPECT_EQ(failed.err, "e\n");
}

}  // namespace
}  // namespace comand
