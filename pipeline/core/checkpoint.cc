#include "pipeline/core/checkpoint.h"

#include <cstdio>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"

namespace comand {
namespace fs = std::filesystem;

CheckpointStore::CheckpointStore(fs::path dir, std::string key, int keep_last)
    : dir_(std::move(dir)), key_(std::move(key)), keep_last_(keep_last) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw InputError(
        dir_.string(), "", "cannot create checkpoint folder: " + ec.message());
  RemoveTempFiles(dir_.string());
  const fs::path state = dir_ / "state.json";
  if (fs::exists(state)) {
    Json j;
    try {
      j = ReadJson(state.string());
    } catch (const InputError&) {
      j = Json::object();  // unreadable state: start over
    }
    if (j.value("key", "") == key_ && j.contains("step") &&
        fs::exists(PathFor(j["step"].get<int64_t>()))) {
      latest_ = j["step"].get<int64_t>();
      return;
    }
  }
  Clear();
}

std::optional<int64_t> CheckpointStore::LatestStep() const { return latest_; }

fs::path CheckpointStore::PathFor(int64_t step) const {
  char name[64];
  std::snprintf(
      name, sizeof(name), "step-%09lld.ckpt", static_cast<long long>(step));
  return dir_ / name;
}

fs::path CheckpointStore::TempPathFor(int64_t step) const {
  return comand::TempPathFor(PathFor(step).string());
}

void CheckpointStore::WriteState() const {
  Json j = {{"key", key_}};
  if (latest_) j["step"] = *latest_;
  WriteJson((dir_ / "state.json").string(), j);
}

void CheckpointStore::Commit(int64_t step) {
  CommitFile(TempPathFor(step).string(), PathFor(step).string());
  const std::optional<int64_t> previous = latest_;
  latest_ = step;
  WriteState();
  // Prune after the state names the new file, never before.
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (entry.path().extension() == ".ckpt") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (size_t i = 0; i + keep_last_ < files.size(); ++i) {
    if (files[i] != PathFor(step)) fs::remove(files[i]);
  }
  (void)previous;
}

void CheckpointStore::Clear() {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec))
    fs::remove_all(entry.path(), ec);
  latest_.reset();
  WriteState();
}

}  // namespace comand
