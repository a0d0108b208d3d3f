// Code versions cannot go stale (pipeline/engine/stage_table.h): each is a
// digest of the sources its stage is built from, computed at build time by
// cmake/code_versions.cmake over the manifest of generated/.
//
// The chain is shown in three links: the versions compiled into this build
// are the digests of the tree as it is now; a byte changed in a scratch copy
// of the tree changes exactly the versions of the stages built from that
// file; and a stage whose recorded version differs from the binary's is
// stale and re-runs, while its inputs are reused.

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/stage_table.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

using Versions = std::map<std::string, std::string>;
using Manifest = std::multimap<std::string, std::string>;  // stage -> file

fs::path ManifestPath() {
  return fs::path(testing::BinaryDir()) / "generated" /
         "code_version_manifest.txt";
}

Manifest ReadManifest() {
  std::ifstream in(ManifestPath());
  Manifest m;
  std::string stage, file;
  while (in >> stage >> file) m.emplace(stage, file);
  return m;
}

// Runs cmake/code_versions.cmake over `source_dir` and parses the versions
// it writes.
Versions Digest(const fs::path& source_dir, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  const fs::path versions = out_dir / "code_versions.cc";
  const testing::ProcessResult r = testing::RunCaptured(
      {"/bin/sh",
       "-c",
       "cmake -DSOURCE_DIR=" + source_dir.string() + " -DMANIFEST=" +
           ManifestPath().string() + " -DOUT_VERSIONS=" + versions.string() +
           " -DOUT_ABI=" + (out_dir / "abi.h").string() +
           " -DABI_HEADERS= -DABI_SALT=test -P " + testing::SourceDir() +
           "/cmake/code_versions.cmake"});
  EXPECT_TRUE(r.exited && r.exit_code == 0) << r.Describe() << r.err;
  std::istringstream text(ReadFile(versions.string()));
  Versions out;
  for (std::string line; std::getline(text, line);) {
    // {"windows", "0123456789abcdef"},
    const size_t a = line.find("{\"");
    if (a == std::string::npos) continue;
    const size_t b = line.find('"', a + 2);
    const size_t c = line.find('"', b + 1);
    out[line.substr(a + 2, b - a - 2)] = line.substr(c + 1, 16);
  }
  return out;
}

TEST(CodeVersion, CompiledVersionsAreTheDigestsOfTheTree) {
  const Versions now = Digest(testing::SourceDir(), testing::TestDir());
  ASSERT_EQ(now.size(), StageTable().size());
  for (const StageTableRow& row : StageTable()) {
    EXPECT_EQ(StageCodeVersion(row.spec.name), now.at(row.spec.name))
        << row.spec.name << ": rebuild (the build's generated versions lag)";
  }
}

TEST(CodeVersion, ChangedByteChangesExactlyTheStagesBuiltFromIt) {
  const fs::path dir = testing::TestDir();
  const fs::path scratch = dir / "src";
  const Manifest manifest = ReadManifest();
  std::set<std::string> files;
  for (const auto& [stage, file] : manifest) files.insert(file);
  for (const std::string& f : files) {
    fs::create_directories((scratch / f).parent_path());
    fs::copy_file(fs::path(testing::SourceDir()) / f, scratch / f);
  }
  const Versions before = Digest(scratch, dir / "before");
  const std::string changed = "stages/windows/windows_stage.cc";
  {
    std::ofstream out(scratch / changed, std::ios::app);
    out << "\n";  // one byte
  }
  const Versions after = Digest(scratch, dir / "after");
  for (const auto& [stage, version] : before) {
    bool built_from = false;
    const auto range = manifest.equal_range(stage);
    for (auto it = range.first; it != range.second; ++it)
      built_from = built_from || it->second == changed;
    EXPECT_EQ(after.at(stage) != version, built_from) << stage;
  }
  EXPECT_NE(after.at("windows"), before.at("windows"));
  EXPECT_EQ(after.at("ingest"), before.at("ingest"));
}

TEST(CodeVersion, StageWithAnotherRecordedVersionReRuns) {
  const std::string work = testing::TestDir();
  const std::string config = testing::SourceDir() + "/configs/smoke.yaml";
  const std::string run =
      "run " + config + " --workdir " + work +
      " --until windows --set ingest.synthetic.num_motions=12";
  ASSERT_EQ(testing::RunComand(run).status, 0);
  // What a build from a changed windows_stage.cc would have recorded.
  const std::string stage_json = work + "/windows/stage.json";
  Json record = ReadJson(stage_json);
  record["code_version"] = "0000000000000000";
  WriteJson(stage_json, record);
  const testing::CommandResult status =
      testing::RunComand("status " + config + " --workdir " + work +
                         " --set ingest.synthetic.num_motions=12");
  EXPECT_NE(status.output.find("ingest done"), std::string::npos)
      << status.output;
  EXPECT_NE(status.output.find("windows stale: code version changed "
                               "(0000000000000000 -> " +
                               StageCodeVersion("windows") + ")"),
            std::string::npos)
      << status.output;
  const testing::CommandResult again = testing::RunComand(run);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("ingest: up to date, reused"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("windows: stale (code version changed"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(ReadJson(stage_json)["code_version"], StageCodeVersion("windows"));
}

}  // namespace
}  // namespace comand
