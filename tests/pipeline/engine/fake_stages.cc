#include "tests/pipeline/engine/fake_stages.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "pipeline/core/checkpoint.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/hdf5_io.h"

namespace comand::testing {
namespace {

std::string g_code_version = "1";

class StageA : public Stage {
 public:
  explicit StageA(const Config& c) {
    const ConfigNode n = c.Section("a");
    n.Read("value", &value_);
    n.Read("slow_bytes", &slow_bytes_);
    n.RejectUnknownKeys({"value", "slow_bytes"});
    CheckGe(n, "value", value_, 0);
  }
  const char* Name() const override { return "a"; }
  Json Params() const override {
    return {{"value", value_}, {"slow_bytes", slow_bytes_}};
  }
  std::string CodeVersion() const override { return "1"; }
  StageReport Run(const RunContext& ctx) override {
    StageReport r;
    WriteFileAtomic((ctx.stage_dir / "a.txt").string(),
                    "a:" + std::to_string(value_));
    r.outputs.push_back("a.txt");
    if (slow_bytes_ > 0) {
      // Many datasets written one after another: a kill lands mid-file.
      Hdf5Writer w((ctx.stage_dir / "big.h5").string());
      const int64_t chunk = 1 << 16;
      for (int64_t done = 0, i = 0; done < slow_bytes_; done += chunk, ++i) {
        std::vector<uint8_t> data(chunk, static_cast<uint8_t>(i * 7 + value_));
        w.WriteU8("/chunk" + std::to_string(i), {chunk}, data.data());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      w.Commit();
      r.outputs.push_back("big.h5");
    }
    r.num_items = 1;
    return r;
  }

 private:
  int value_ = 1;
  int64_t slow_bytes_ = 0;
};

class StageB : public Stage {
 public:
  explicit StageB(const Config& c) {
    const ConfigNode n = c.Section("b");
    n.Read("suffix", &suffix_);
    n.RejectUnknownKeys({"suffix"});
  }
  const char* Name() const override { return "b"; }
  Json Params() const override { return {{"suffix", suffix_}}; }
  std::string CodeVersion() const override { return g_code_version; }
  StageReport Run(const RunContext& ctx) override {
    std::string a = ReadFile((ctx.InputDir("a") / "a.txt").string());
    std::transform(a.begin(), a.end(), a.begin(), ::toupper);
    WriteFileAtomic((ctx.stage_dir / "b.txt").string(), a + suffix_);
    StageReport r;
    r.outputs = {"b.txt"};
    r.num_items = 1;
    return r;
  }

 private:
  std::string suffix_ = "-b";
};

class StageT : public Stage {
 public:
  explicit StageT(const Config& c) {
    const ConfigNode n = c.Section("t");
    n.Read("steps", &steps_);
    n.Read("step_ms", &step_ms_);
    n.RejectUnknownKeys({"steps", "step_ms"});
    CheckGt(n, "steps", steps_, 0);
  }
  const char* Name() const override { return "t"; }
  Json Params() const override { return {{"steps", steps_}}; }
  std::string CodeVersion() const override { return "1"; }
  bool UsesCheckpoints() const override { return true; }
  StageReport Run(const RunContext& ctx) override {
    int64_t start = 0, sum = 0;
    if (auto last = ctx.checkpoints->LatestStep()) {
      start = *last + 1;
      sum = std::stoll(ReadFile(ctx.checkpoints->PathFor(*last).string()));
    }
    int ran = 0;
    for (int64_t step = start; step < steps_; ++step) {
      std::this_thread::sleep_for(std::chrono::milliseconds(step_ms_));
      sum += step;
      ++ran;
      std::ofstream(ctx.checkpoints->TempPathFor(step)) << sum;
      ctx.checkpoints->Commit(step);
    }
    WriteFileAtomic((ctx.stage_dir / "t.txt").string(),
                    "sum=" + std::to_string(sum));
    StageReport r;
    r.outputs = {"t.txt"};
    r.num_items = steps_;
    r.timing["steps_this_process"] = ran;
    r.timing["resumed_from"] = start;
    return r;
  }

 private:
  int steps_ = 5;
  int step_ms_ = 0;
};

class StageC : public Stage {
 public:
  explicit StageC(const Config& c) {
    c.Section("c").RejectUnknownKeys(std::vector<std::string>{});
  }
  const char* Name() const override { return "c"; }
  Json Params() const override { return Json::object(); }
  std::string CodeVersion() const override { return "1"; }
  StageReport Run(const RunContext& ctx) override {
    const std::string b = ReadFile((ctx.InputDir("b") / "b.txt").string());
    const std::string t = ReadFile((ctx.InputDir("t") / "t.txt").string());
    WriteFileAtomic((ctx.stage_dir / "c.txt").string(), b + "|" + t);
    StageReport r;
    r.outputs = {"c.txt"};
    r.num_items = 1;
    return r;
  }
};

}  // namespace

void SetFakeCodeVersion(const std::string& version) {
  g_code_version = version;
}

Registry FakeRegistry() {
  std::vector<StageEntry> e;
  e.push_back({"a", {}, false, [](const Config& c) {
                 return std::make_unique<StageA>(c);
               }});
  e.push_back({"b", {"a"}, false, [](const Config& c) {
                 return std::make_unique<StageB>(c);
               }});
  e.push_back({"t", {"a"}, false, [](const Config& c) {
                 return std::make_unique<StageT>(c);
               }});
  e.push_back({"c", {"b", "t"}, false, [](const Config& c) {
                 return std::make_unique<StageC>(c);
               }});
  return Registry(std::move(e));
}

}  // namespace comand::testing
