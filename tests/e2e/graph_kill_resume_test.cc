// Kill-and-resume of the whole real graph (issue #9): the `comand` binary
// with its torch plugin on a micro config, from ingest to report.
//
// - One uninterrupted reference run.
// - A run killed with SIGKILL inside every stage in turn, at a seeded random
//   point of the stage: the test reads the child's log and kills once the
//   stage's "=== STAGE ===" heading has appeared and a random fraction of
//   the stage's reference time has passed (training stages: also after their
//   first checkpoint of this run). A kill counts for the stage only when the
//   stage's stage.json is still absent afterwards; a miss is retried with a
//   shorter delay (and --force). After each kill every completed stage
//   already hashes as the reference. Resumed to completion, every stage's
//   outputs hash as the reference's, the training stages report that they
//   resumed from a checkpoint, and no temporary file is left.
// - Failed writes: a file size limit (RLIMIT_FSIZE with SIGXFSZ ignored:
//   write() fails with EFBIG), a full disk (a small tmpfs, when the test may
//   mount one) and an unwritable work directory (a path through a regular
//   file; a read-only bind mount as root, else mode 0555): the run ends
//   with exit status 1 and a message naming the path and the problem, no
//   signal, no temporary file, completed stages untouched; with the space
//   or the permission back, the run resumes to the reference hashes.
//
// The reference run is shared by the tests of this binary, which CTest runs
// as one process.

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pipeline/core/json_io.h"
#include "tests/testing/test_util.h"

extern char** environ;

namespace comand {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kStages = {"ingest",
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
const std::set<std::string> kTraining = {"pae", "l2m", "t2l", "evaluator"};

// smoke.yaml, smaller: the whole graph in about 20 s on 2 cores, every
// training stage with several checkpoints, no metric gates.
const char* kMicroConfig = R"(# graph_kill_resume_test: the micro run
device: cpu
threads: 2
seed: 3
ingest:
  source: synthetic
  synthetic:
    num_motions: 48
    min_seconds: 2.0
    max_seconds: 4.0
windows:
  train_stride: 10
pae:
  hidden_channels: 4
  latent_channels: 2
  batch_size: 32
  steps: 60
clusters:
  k: 6
  n_init: 2
  tsne_iterations: 250
l2m:
  model_dim: 32
  ff_dim: 64
  num_layers: 1
  num_heads: 2
  max_frames: 60
  batch_size: 8
  steps: 40
t2l:
  text_features: hashed_bag
  model_dim: 32
  ff_dim: 64
  num_layers: 1
  num_heads: 2
  batch_size: 8
  steps: 40
evaluator:
  text_hidden: 32
  motion_hidden: 32
  movement_hidden: 32
  embedding_size: 16
  batch_size: 8
  steps: 80
evaluate:
  replications: 3
  crops_per_item: 8
  multiaction: false
generate:
  match_exact: true
  match_k: 3
  mm_num_repeats: 12
ik:
  method: analytic
)";

// ------------------------------------------------------------ processes

// A `comand run` child whose stdout and stderr go into a pipe that the test
// drains while it polls.
class Child {
 public:
  // With file_size_limit > 0 the child gets RLIMIT_FSIZE of that many bytes
  // and ignores SIGXFSZ, so that a write past it fails with EFBIG.
  Child(const std::vector<std::string>& argv, int64_t file_size_limit = 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) {
      ADD_FAILURE() << "pipe: " << std::strerror(errno);
      ended_ = true;
      return;
    }
    pid_ = fork();
    if (pid_ < 0) {
      ADD_FAILURE() << "fork: " << std::strerror(errno);
      close(fds[0]);
      close(fds[1]);
      ended_ = true;
      return;
    }
    if (pid_ == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      if (file_size_limit > 0) {
        signal(SIGXFSZ, SIG_IGN);  // exec keeps an ignored disposition
        const rlimit limit = {static_cast<rlim_t>(file_size_limit),
                              static_cast<rlim_t>(file_size_limit)};
        setrlimit(RLIMIT_FSIZE, &limit);
      }
      execve(args[0], args.data(), environ);
      const char* message = "execve failed\n";
      (void)!write(2, message, std::strlen(message));
      _exit(127);
    }
    close(fds[1]);
    fd_ = fds[0];
    fcntl(fd_, F_SETFL, O_NONBLOCK);
  }
  ~Child() {
    if (pid_ > 0 && !ended_) {
      kill(pid_, SIGKILL);
      Wait();
    }
    if (fd_ >= 0) close(fd_);
  }

  // Reads what the child wrote so far; returns true while it runs.
  bool Poll() {
    if (pid_ <= 0) return false;
    Drain();
    if (ended_) return false;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      ended_ = true;
      Drain();
    }
    return !ended_;
  }
  void Kill() {
    if (pid_ > 0) kill(pid_, SIGKILL);
    Wait();
  }
  void Wait() {
    if (pid_ <= 0) return;
    if (!ended_) {
      while (waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
      }
      ended_ = true;
    }
    // Blocking reads until EOF: every writer is gone.
    fcntl(fd_, F_SETFL, 0);
    Drain();
  }
  bool Exited() const { return ended_ && WIFEXITED(status_); }
  int ExitCode() const { return Exited() ? WEXITSTATUS(status_) : -1; }
  bool Signalled() const { return ended_ && WIFSIGNALED(status_); }
  const std::string& output() const { return output_; }

 private:
  void Drain() {
    char buf[8192];
    while (true) {
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n > 0) {
        output_.append(buf, n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      break;
    }
  }
  pid_t pid_ = -1;
  int fd_ = -1;
  int status_ = 0;
  bool ended_ = false;
  std::string output_;
};

std::vector<std::string> RunArgs(const std::string& config,
                                 const std::string& work,
                                 const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {
      testing::BinaryDir() + "/comand", "run", config, "--workdir", work};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// Runs to the end; returns the output, with a failure when it did not
// succeed.
std::string RunToEnd(const std::string& config, const std::string& work) {
  Child child(RunArgs(config, work));
  child.Wait();
  EXPECT_EQ(child.ExitCode(), 0) << child.output();
  return child.output();
}

// ------------------------------------------------------------ artifacts

// stage -> its stage.json "outputs" (stages without a stage.json: absent).
Json Outputs(const std::string& work) {
  Json all = Json::object();
  for (const auto& s : kStages) {
    const fs::path json = fs::path(work) / s / "stage.json";
    if (fs::exists(json)) all[s] = ReadJson(json.string())["outputs"];
  }
  return all;
}

// Every "<name>.tmp<digits>" file or folder under `work`.
std::vector<std::string> TempFiles(const std::string& work) {
  static const std::regex kTemp(R"(.*\.tmp[0-9]+$)");
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(work, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (std::regex_match(it->path().filename().string(), kTemp))
      found.push_back(it->path().string());
  }
  return found;
}

int64_t TreeBytes(const std::string& dir) {
  int64_t total = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  }
  return total;
}

// Every completed stage under `work` hashes as in the reference.
void ExpectCompletedStagesMatch(const Json& outputs,
                                const Json& reference,
                                const std::string& when) {
  for (const auto& [stage, files] : outputs.items())
    EXPECT_EQ(files, reference[stage]) << stage << " " << when;
}

struct Reference {
  std::string dir, config, work;
  Json outputs;
  std::map<std::string, double> seconds;  // timing.json "seconds"
  int64_t bytes = 0;                      // the work directory's size
};

// The reference run, made once per process (the tests share it).
const Reference& GetReference() {
  static const Reference ref = [] {
    Reference r;
    r.dir = (fs::temp_directory_path() / "comand_test" /
             "GraphKillResume.reference")
                .string();
    fs::remove_all(r.dir);
    fs::create_directories(r.dir);
    r.config = r.dir + "/micro.yaml";
    std::ofstream(r.config) << kMicroConfig;
    r.work = r.dir + "/work";
    const auto t0 = Clock::now();
    RunToEnd(r.config, r.work);
    std::printf("reference run: %.1f s\n",
                std::chrono::duration<double>(Clock::now() - t0).count());
    r.outputs = Outputs(r.work);
    for (const auto& s : kStages) {
      const fs::path timing = fs::path(r.work) / s / "timing.json";
      r.seconds[s] = fs::exists(timing)
                         ? ReadJson(timing.string())["seconds"].get<double>()
                         : 0.0;
    }
    r.bytes = TreeBytes(r.work);
    return r;
  }();
  return ref;
}

// Whether a training stage has committed a checkpoint (its state.json names
// a step).
bool HasCheckpoint(const std::string& work, const std::string& stage) {
  const std::string state = work + "/" + stage + "/checkpoints/state.json";
  if (!fs::exists(state)) return false;
  try {
    return ReadJson(state).contains("step");
  } catch (const std::exception&) {
    return false;  // replaced atomically, but a read can race the rename
  }
}

// Runs the graph in `work` and kills it inside `stage`, `delay` seconds
// after the stage's heading (training stages: and after a checkpoint of this
// run). Returns whether the kill landed inside the stage.
bool KillInside(const Reference& ref,
                const std::string& work,
                const std::string& stage,
                double delay,
                bool force) {
  std::vector<std::string> extra;
  if (force) extra = {"--force", stage};
  Child child(RunArgs(ref.config, work, extra));
  const std::string heading = "=== " + stage + " ===";
  std::optional<Clock::time_point> entered;
  while (child.Poll()) {
    if (!entered && child.output().find(heading) != std::string::npos)
      entered = Clock::now();
    const bool ready =
        entered &&
        std::chrono::duration<double>(Clock::now() - *entered).count() >= delay;
    if (ready && (!kTraining.count(stage) || HasCheckpoint(work, stage))) {
      child.Kill();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  child.Wait();
  // A run that ended by itself (a kill that missed the last stage) must
  // have succeeded.
  if (!child.Signalled())
    EXPECT_EQ(child.ExitCode(), 0) << stage << ":\n" << child.output();
  return entered && !fs::exists(work + "/" + stage + "/stage.json");
}

TEST(GraphKillResume, KillsInsideEveryStageResumeToTheReferenceHashes) {
  const Reference& ref = GetReference();
  ASSERT_EQ(ref.outputs.size(), kStages.size()) << "the reference run failed";
  const std::string work = testing::TestDir() + "/killed";
  std::mt19937 rng(20261213);
  for (const auto& stage : kStages) {
    // A random point in the first half of the stage's reference time.
    double delay = std::uniform_real_distribution<double>(0.0, 0.5)(rng) *
                   ref.seconds.at(stage);
    bool landed = false;
    for (int attempt = 0; attempt < 4 && !landed; ++attempt) {
      // A completed stage (a missed kill) reruns only when forced.
      const bool done = fs::exists(work + "/" + stage + "/stage.json");
      landed = KillInside(ref, work, stage, delay, done);
      std::printf("kill in %-9s after %.3f s: %s\n",
                  stage.c_str(),
                  delay,
                  landed ? "inside" : "missed");
      delay /= 4;
      // Whatever was left: every completed stage is complete and correct.
      ExpectCompletedStagesMatch(
          Outputs(work), ref.outputs, "after a kill in " + stage);
    }
    EXPECT_TRUE(landed) << "no kill landed inside " << stage;
    if (stage == "clusters") {
      // What a kill inside one of its sample writes leaves, in a subfolder
      // of the stage: the rerun removes it (the final check below).
      fs::create_directories(work + "/clusters/samples");
      std::ofstream(work + "/clusters/samples/cluster_0_0.npy.tmp4242")
          << "partial";
    }
  }
  RunToEnd(ref.config, work);
  EXPECT_EQ(Outputs(work), ref.outputs);
  EXPECT_EQ(TempFiles(work), std::vector<std::string>());
  for (const auto& stage : kTraining) {
    const Json timing = ReadJson(work + "/" + stage + "/timing.json");
    EXPECT_GT(timing.value("resumed_from_step", 0), 0)
        << stage << " did not resume from its checkpoint: " << timing.dump();
  }
}

// ------------------------------------------------------------ failures

// The last line of the output that carries glog's error mark.
std::string ErrorLine(const std::string& output) {
  std::string last;
  size_t start = 0;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    if (!line.empty() && line[0] == 'E') last = line;
    start = end + 1;
  }
  return last;
}

// A failed run: exit status 1 (no signal), a one-line error naming `path`
// and `problem`, no temporary file, and completed stages as in the
// reference.
void ExpectCleanFailure(const Child& child,
                        const Reference& ref,
                        const std::string& work,
                        const std::string& path,
                        const std::vector<std::string>& problems) {
  EXPECT_FALSE(child.Signalled()) << child.output();
  EXPECT_EQ(child.ExitCode(), 1) << child.output();
  const std::string error = ErrorLine(child.output());
  std::printf("error line: %s\n", error.c_str());
  EXPECT_NE(error.find(path), std::string::npos) << child.output();
  bool named = false;
  for (const auto& p : problems)
    named = named || error.find(p) != std::string::npos;
  EXPECT_TRUE(named) << error;
  EXPECT_EQ(TempFiles(work), std::vector<std::string>());
  ExpectCompletedStagesMatch(Outputs(work), ref.outputs, "after the failure");
}

// Unmounts `dir` (when not empty) at the end of the scope, also when an
// assertion returns early.
struct Unmount {
  explicit Unmount(std::string dir) : dir(std::move(dir)) {}
  ~Unmount() {
    if (!dir.empty()) umount2(dir.c_str(), MNT_DETACH);
  }
  std::string dir;
};

// Mounts a tmpfs of `bytes` at `dir` (root only); false when not allowed.
bool MountTmpfs(const std::string& dir, int64_t bytes, bool remount) {
  const std::string options = "size=" + std::to_string(bytes);
  return mount("tmpfs",
               dir.c_str(),
               "tmpfs",
               remount ? MS_REMOUNT : 0,
               options.c_str()) == 0;
}

// A copy of the reference run with `stage` and every stage after it
// removed: a work directory that an interrupted run left.
void CopyReferenceUpTo(const Reference& ref,
                       const std::string& stage,
                       const std::string& work) {
  fs::create_directories(work);
  for (const auto& s : kStages) {
    if (s == stage) break;
    fs::copy(ref.work + "/" + s, work + "/" + s, fs::copy_options::recursive);
  }
}

// A file size limit (RLIMIT_FSIZE, SIGXFSZ ignored, so that write() fails
// with EFBIG) between the largest file of the other stages and the largest
// file of ik (its generation cache): the run fails inside ik's HDF5 write.
TEST(GraphKillResume, FileSizeLimitFailsCleanlyAndResumes) {
  const Reference& ref = GetReference();
  ASSERT_EQ(ref.outputs.size(), kStages.size()) << "the reference run failed";
  int64_t ik_largest = 0, others_largest = 0;
  for (const auto& entry : fs::recursive_directory_iterator(ref.work)) {
    if (!entry.is_regular_file()) continue;
    const bool ik = entry.path().parent_path().filename() == "ik";
    int64_t& largest = ik ? ik_largest : others_largest;
    largest = std::max<int64_t>(largest, entry.file_size());
  }
  ASSERT_LT(others_largest, ik_largest);
  const int64_t limit = (others_largest + ik_largest) / 2;
  const std::string work = testing::TestDir() + "/work";
  CopyReferenceUpTo(ref, "ik", work);
  {
    Child child(RunArgs(ref.config, work), limit);
    child.Wait();
    ExpectCleanFailure(
        child, ref, work, work + "/ik/cache.h5", {"File too large"});
    EXPECT_EQ(Outputs(work).size(), 8u);  // ingest ... generate
  }
  RunToEnd(ref.config, work);
  EXPECT_EQ(Outputs(work), ref.outputs);
  EXPECT_EQ(TempFiles(work), std::vector<std::string>());
}

// A full tmpfs (root only: mounting needs CAP_SYS_ADMIN): the run resumes
// from l2m on a disk with room for a quarter of what the rest writes, so a
// training stage's checkpoint (torch::save) or a later write runs out.
TEST(GraphKillResume, FullDiskFailsCleanlyAndResumesWithSpace) {
  const Reference& ref = GetReference();
  ASSERT_EQ(ref.outputs.size(), kStages.size()) << "the reference run failed";
  const std::string dir = testing::TestDir();
  const std::string mnt = dir + "/disk", work = mnt + "/work";
  const std::string copied = dir + "/copied";
  fs::create_directories(mnt);
  CopyReferenceUpTo(ref, "l2m", copied);
  const int64_t done = TreeBytes(copied);
  const int64_t room = done + (ref.bytes - done) / 4;
  if (geteuid() != 0 || !MountTmpfs(mnt, room, false))
    GTEST_SKIP() << "cannot mount a tmpfs (not root); the file size limit "
                    "test covers failed writes";
  const Unmount unmount(mnt);
  fs::copy(copied, work, fs::copy_options::recursive);
  std::printf("full disk: a tmpfs of %lld bytes (the run writes %lld)\n",
              static_cast<long long>(room),
              static_cast<long long>(ref.bytes));
  {
    Child child(RunArgs(ref.config, work));
    child.Wait();
    ExpectCleanFailure(
        child, ref, work, work, {"No space left on device", "is full"});
    EXPECT_LT(Outputs(work).size(), kStages.size());
  }
  ASSERT_TRUE(MountTmpfs(mnt, 8 * ref.bytes, true));
  RunToEnd(ref.config, work);
  EXPECT_EQ(Outputs(work), ref.outputs);
  EXPECT_EQ(TempFiles(work), std::vector<std::string>());
}

TEST(GraphKillResume, UnwritableWorkDirFailsCleanlyAndResumes) {
  const Reference& ref = GetReference();
  ASSERT_EQ(ref.outputs.size(), kStages.size()) << "the reference run failed";
  const std::string dir = testing::TestDir();
  // A work directory whose path runs through a regular file.
  {
    std::ofstream(dir + "/file") << "not a folder";
    Child child(RunArgs(ref.config, dir + "/file/work"));
    child.Wait();
    ExpectCleanFailure(child,
                       ref,
                       dir + "/file/work",
                       dir + "/file/work/ingest",
                       {"Not a directory"});
  }
  // The reference run up to generate, made unwritable: mode 0555, or for
  // root, who ignores file modes, a read-only bind mount of the folder.
  const std::string work = dir + "/work";
  CopyReferenceUpTo(ref, "ik", work);
  const bool root = geteuid() == 0;
  std::unique_ptr<Unmount> unmount;
  auto make_unwritable = [&]() -> bool {
    if (!root) {
      fs::permissions(work, fs::perms(0555));
      if (fs::exists(work + "/ik"))
        fs::permissions(work + "/ik", fs::perms(0555));
      return true;
    }
    if (mount(work.c_str(), work.c_str(), nullptr, MS_BIND, nullptr) != 0)
      return false;
    unmount = std::make_unique<Unmount>(work);
    return mount(nullptr,
                 work.c_str(),
                 nullptr,
                 MS_REMOUNT | MS_BIND | MS_RDONLY,
                 nullptr) == 0;
  };
  auto make_writable = [&] {
    unmount.reset();  // unmounts
    fs::permissions(work, fs::perms(0755));
    if (fs::exists(work + "/ik"))
      fs::permissions(work + "/ik", fs::perms(0755));
  };
  const std::vector<std::string> problems = {"Read-only file system",
                                             "Permission denied"};
  if (!make_unwritable()) {
    // Root without mounts (a container): a regular file where ik's folder
    // goes instead.
    make_writable();
    std::ofstream(work + "/ik") << "not a folder";
    Child child(RunArgs(ref.config, work));
    child.Wait();
    ExpectCleanFailure(
        child, ref, work, work + "/ik", {"Not a directory", "not a folder"});
    fs::remove(work + "/ik");
    RunToEnd(ref.config, work);
    EXPECT_EQ(Outputs(work), ref.outputs);
    return;
  }
  {
    // ik's folder cannot be created.
    Child child(RunArgs(ref.config, work));
    child.Wait();
    ExpectCleanFailure(child, ref, work, work + "/ik", problems);
    EXPECT_EQ(Outputs(work).size(), 8u);
  }
  make_writable();
  fs::create_directories(work + "/ik");  // left by an interrupted run
  ASSERT_TRUE(make_unwritable());
  {
    // ik runs, then cannot create its generation cache.
    Child child(RunArgs(ref.config, work));
    child.Wait();
    ExpectCleanFailure(child, ref, work, work + "/ik/cache.h5", problems);
    EXPECT_EQ(Outputs(work).size(), 8u);
  }
  make_writable();
  RunToEnd(ref.config, work);
  EXPECT_EQ(Outputs(work), ref.outputs);
  EXPECT_EQ(TempFiles(work), std::vector<std::string>());
}

}  // namespace
}  // namespace comand
