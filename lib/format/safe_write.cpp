#include "format/safe_write.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "format/file_io.hpp"

namespace breccia {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a fifo";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string parent_of(const std::string& p) {
  const std::string d = std::filesystem::path(p).parent_path().string();
  return d.empty() ? "." : d;
}

std::string base_of(const std::string& p) { return std::filesystem::path(p).filename().string(); }

/// Removes "<base>.tmp.<pid>[.<n>]" beside `target` left by processes that no
/// longer exist; a live process's temporary is never touched.
void remove_stale_temps(const std::string& target) {
  const std::string dir = parent_of(target), prefix = base_of(target) + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  const pid_t self = ::getpid();
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    std::size_t k = 0;
    long long pid = 0;
    while (k < rest.size() && rest[k] >= '0' && rest[k] <= '9' && k < 12) pid = pid * 10 + (rest[k++] - '0');
    if (k == 0 || (k < rest.size() && rest[k] != '.')) continue;
    if (pid <= 0 || pid == self || pid > INT32_MAX) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    ::unlink((dir + "/" + name).c_str());
  }
  ::closedir(d);
}

std::atomic<unsigned> g_temp_counter{0};

}  // namespace

std::string resolve_write_target(const std::string& path) {
  if (path.empty()) throw FileError("empty output path");
  std::string cur = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(cur.c_str(), &st) != 0) {
      const int e = errno;
      const std::string shown = cur == path ? path : path + " (-> " + cur + ")";
      if (e != ENOENT) throw FileError(shown + ": cannot write: " + errno_text(e));
      struct stat ds {};
      const std::string dir = parent_of(cur);
      if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
        throw FileError(shown + ": cannot write: directory " + dir + " does not exist");
      return cur;
    }
    if (S_ISLNK(st.st_mode)) {
      std::string to(static_cast<std::size_t>(st.st_size > 0 ? st.st_size : 4096) + 1, '\0');
      const ssize_t n = ::readlink(cur.c_str(), to.data(), to.size());
      if (n < 0) throw FileError(cur + ": cannot read symbolic link: " + errno_text(errno));
      to.resize(static_cast<std::size_t>(n));
      cur = !to.empty() && to[0] == '/' ? to : parent_of(cur) + "/" + to;
      continue;
    }
    if (S_ISREG(st.st_mode)) return cur;
    const std::string shown = cur == path ? path : path + " (-> " + cur + ")";
    throw FileError(shown + ": is " + kind_of(st.st_mode) + ", not a regular file: refusing to write over it");
  }
  throw FileError(path + ": too many levels of symbolic links");
}

bool write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = ENOSPC;  // no progress: treat as a full device
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

AtomicFile::AtomicFile(const std::string& path) : path_(path), target_(resolve_write_target(path)) {
  remove_stale_temps(target_);
  tmp_ = target_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_temp_counter++);
  ::unlink(tmp_.c_str());  // a leftover of an earlier process with this pid
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int e = errno;
    tmp_.clear();
    throw FileError(path_ + ": cannot create a temporary beside it: " + errno_text(e));
  }
  // Replacing a file keeps its permissions.
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) (void)::fchmod(fd_, st.st_mode & 07777);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  buf_.clear();
}

void AtomicFile::flush_buffer() {
  if (fd_ < 0) throw FileError(path_ + ": write after commit or failure");
  if (buf_.empty()) return;
  if (!write_all(fd_, buf_.data(), buf_.size())) {
    const int e = errno;
    discard();
    throw FileError(path_ + ": write failed: " + errno_text(e) + " (nothing was written to " + path_ + ")");
  }
  buf_.clear();
}

void AtomicFile::write(std::string_view s) {
  if (fd_ < 0) throw FileError(path_ + ": write after commit or failure");
  buf_.append(s);
  if (buf_.size() >= (std::size_t{1} << 20)) flush_buffer();
}

void AtomicFile::commit() {
  flush_buffer();
  auto fail = [&](const char* what, int e) {
    discard();
    throw FileError(path_ + ": " + what + " failed: " + errno_text(e) + " (nothing was written to " + path_ + ")");
  };
  if (::fsync(fd_) != 0) fail("fsync", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) fail("rename from the temporary", errno);
  tmp_.clear();
  fsync_parent_dir(target_);
}

int open_stream_target(const std::string& path) {
  const std::string target = resolve_write_target(path);
  // O_NOFOLLOW: the resolved target must not have become a link since.
  const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) throw FileError(path + ": cannot create: " + errno_text(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path + ": not a regular file: refusing to write to it");
  }
  return fd;
}

void write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

void write_text_atomic(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace breccia
