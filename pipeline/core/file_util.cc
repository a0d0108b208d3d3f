#include "pipeline/core/file_util.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include "pipeline/core/error.h"
#include "pipeline/core/sha256.h"

namespace comand {
namespace fs = std::filesystem;

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string ReadGzip(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr)
    throw InputError(
        path, "", std::string("cannot open: ") + std::strerror(errno));
  gzbuffer(file, 1 << 17);
  std::string out;
  std::vector<char> chunk(1 << 17);
  while (true) {
    const int n =
        gzread(file, chunk.data(), static_cast<unsigned>(chunk.size()));
    if (n < 0) {
      int code = 0;
      const std::string message = gzerror(file, &code);
      gzclose(file);
      throw InputError(path, "", "corrupt gzip data: " + message);
    }
    if (n == 0) break;
    out.append(chunk.data(), n);
  }
  // gzread returns 0 at a truncated end too; gzclose_r reports it as
  // Z_BUF_ERROR.
  const int rc = gzclose(file);
  if (rc == Z_BUF_ERROR) throw InputError(path, "", "truncated gzip stream");
  if (rc != Z_OK) throw InputError(path, "", "corrupt gzip stream");
  return out;
}

}  // namespace

std::string TempPathFor(const std::string& path) {
  return path + ".tmp" + std::to_string(static_cast<long>(getpid()));
}

std::string ReadFile(const std::string& path) {
  if (EndsWith(path, ".gz")) return ReadGzip(path);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(
        path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string out((std::istreambuf_iterator<char>(in)),
                  std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, "", "read error");
  return out;
}

void CommitFile(const std::string& from, const std::string& to) {
  const int fd = ::open(from.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(from.c_str());
    throw InputError(
        to, "", "cannot rename " + from + " into place: " + reason);
  }
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = TempPathFor(path);
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    throw InputError(
        path, "", std::string("cannot create: ") + std::strerror(errno));
  const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool flushed = std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw InputError(path,
                     "",
                     std::string("write failed: ") +
                         std::strerror(saved_errno ? saved_errno : EIO));
  }
  CommitFile(tmp, path);
}

int RemoveTempFiles(const std::string& dir, bool recursive) {
  static const std::regex kTemp(R"(.*\.tmp[0-9]+$)");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  // Collect first: removing entries while iterating invalidates the
  // iterator.
  std::vector<fs::path> found;
  auto visit = [&](const fs::directory_entry& entry) {
    if (std::regex_match(entry.path().filename().string(), kTemp))
      found.push_back(entry.path());
  };
  if (recursive) {
    for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end;
         it.increment(ec)) {
      visit(*it);
    }
  } else {
    for (const auto& entry : fs::directory_iterator(dir, ec)) visit(entry);
  }
  int removed = 0;
  for (const fs::path& path : found) {
    if (fs::remove_all(path, ec) > 0) ++removed;
  }
  return removed;
}

std::string Sha256Hex(const std::string& bytes) {
  Sha256 h;
  h.Update(bytes.data(), bytes.size());
  return h.HexDigest();
}

std::string Sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(
        path, "", std::string("cannot open: ") + std::strerror(errno));
  Sha256 h;
  std::vector<char> chunk(1 << 20);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    h.Update(chunk.data(), static_cast<size_t>(in.gcount()));
  }
  return h.HexDigest();
}

}  // namespace comand
