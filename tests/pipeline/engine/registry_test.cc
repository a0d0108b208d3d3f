// The registry built from the stage table (pipeline/engine/registry.h).

#include "pipeline/engine/registry.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/options.h"
#include "pipeline/engine/stage_table.h"

namespace comand {
namespace {

Json NoParams(const Config&) { return Json::object(); }
int64_t NoBytes(const RunContext&) { return 0; }
StageReport NoRun(const RunContext&) { return {}; }

TEST(Registry, DefaultGraphIsTheContractsOrder) {
  const std::vector<std::string> expected = {"ingest",
                                             "windows",
                                             "pae",
                                             "latents",
                                             "clusters",
                                             "l2m",
                                             "t2l",
                                             "generate",
                                             "ik",
                                             "evaluator",
                                             "evaluate",
                                             "report"};
  EXPECT_EQ(DefaultRegistry().Names(), expected);
  // Every row declares what the engine needs (else DefaultRegistry aborts).
  for (const StageTableRow& row : StageTable()) {
    EXPECT_NE(row.spec.params, nullptr) << row.spec.name;
    EXPECT_NE(row.spec.memory, nullptr) << row.spec.name;
    EXPECT_FALSE(StageCodeVersion(row.spec.name).empty()) << row.spec.name;
  }
}

TEST(Registry, TorchStagesAreTheOnesWithATorchTarget) {
  for (const StageEntry& e : DefaultRegistry().entries()) {
    const bool torch = e.name == "pae" || e.name == "latents" ||
                       e.name == "l2m" || e.name == "t2l" ||
                       e.name == "generate" || e.name == "evaluator" ||
                       e.name == "evaluate";
    EXPECT_EQ(e.torch, torch) << e.name;
  }
}

TEST(RegistryDeathTest, StageWithoutMemoryEstimateIsRefusedAtStartUp) {
  StageTableRow row;
  row.spec.name = "nomem";
  row.spec.params = NoParams;
  row.spec.docs = NoOptionDocs;
  row.run = NoRun;
  EXPECT_DEATH(RegistryFromTable({row}), "nomem: StageSpec has no memory");
  row.spec.memory = NoBytes;
  EXPECT_EQ(RegistryFromTable({row}).Names(),
            std::vector<std::string>{"nomem"});
}

TEST(RegistryDeathTest, StageWithoutParamsIsRefusedAtStartUp) {
  StageTableRow row;
  row.spec.name = "noparams";
  row.spec.memory = NoBytes;
  row.spec.docs = NoOptionDocs;
  row.run = NoRun;
  EXPECT_DEATH(RegistryFromTable({row}), "noparams: StageSpec has no params");
}

TEST(RegistryDeathTest, StageWithoutOptionDocsIsRefusedAtStartUp) {
  StageTableRow row;
  row.spec.name = "nodocs";
  row.spec.params = NoParams;
  row.spec.memory = NoBytes;
  row.run = NoRun;
  EXPECT_DEATH(RegistryFromTable({row}),
               "nodocs: StageSpec has no option docs");
}

}  // namespace
}  // namespace comand
