// One process at a time in a test's folder: a second `run --test`, `run` or
// `resume` of the same test would interleave its rows, checkpoints and
// summary with the first's. The lock is flock(2) on DIR/.breccia.lock, so
// the kernel releases it when its process dies (kill -9 included) and it
// works on NFS (where flock is a POSIX lock of the whole file).
#pragma once
#include <stdexcept>
#include <string>

namespace breccia {

/// Another process holds the folder's lock: the message names the folder.
struct AlreadyRunning : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class TestFolderLock {
 public:
  /// Takes the lock of the folder `dir` (which must exist) without waiting:
  /// throws AlreadyRunning when another process holds it, FileError when the
  /// lock file cannot be made (or is not a regular file). On a file system
  /// without locks (flock fails with ENOLCK, EOPNOTSUPP) it goes on unlocked.
  explicit TestFolderLock(const std::string& dir);
  TestFolderLock(const TestFolderLock&) = delete;
  TestFolderLock& operator=(const TestFolderLock&) = delete;
  /// Removes the lock file and releases the lock: a finished test's folder
  /// keeps no trace of it (one left by a killed process is taken over).
  ~TestFolderLock();

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace breccia
