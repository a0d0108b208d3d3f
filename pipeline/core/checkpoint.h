#pragma once
// Checkpoints of a training stage (architecture.md §4: training stages resume
// from their last checkpoint after a kill).
//
// A store lives in "<stage_dir>/checkpoints/" and is tied to a key: the hash
// of the stage's parameters, inputs and code version. A checkpoint made under
// another key is never resumed (the folder is cleared instead). The stage
// writes each checkpoint to PathFor(step)'s temporary name and calls
// Commit(step): the file is renamed into place and state.json records it,
// both atomically, so the latest committed checkpoint survives a SIGKILL at
// any point.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace comand {

class CheckpointStore {
 public:
  // Opens (creating) `dir`. Clears it if its recorded key differs from `key`.
  CheckpointStore(std::filesystem::path dir,
                  std::string key,
                  int keep_last = 2);

  // The last committed step, if any.
  std::optional<int64_t> LatestStep() const;
  // Path of the committed checkpoint of `step` ("step-000042.ckpt").
  std::filesystem::path PathFor(int64_t step) const;
  // The temporary name to write step's checkpoint to before Commit().
  std::filesystem::path TempPathFor(int64_t step) const;
  // Renames TempPathFor(step) into place, records it, prunes older ones.
  void Commit(int64_t step);
  // Removes every checkpoint (when the stage has finished).
  void Clear();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void WriteState() const;
  std::filesystem::path dir_;
  std::string key_;
  int keep_last_;
  std::optional<int64_t> latest_;
};

}  // namespace comand
