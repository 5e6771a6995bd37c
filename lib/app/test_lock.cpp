#include "app/test_lock.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "format/file_io.hpp"

namespace breccia {

TestFolderLock::TestFolderLock(const std::string& dir) : path_(dir + "/.breccia.lock") {
  // The holder removes the file when it ends: a lock taken on a file that was
  // removed (or replaced) meanwhile guards nothing, so it is taken again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
    if (fd < 0) throw FileError("cannot create the lock " + path_ + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw FileError(path_ + " is not a regular file: cannot lock the folder " + dir);
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      if (e == ENOLCK || e == EOPNOTSUPP || e == ENOSYS) {
        fd_ = fd;  // no locks here: go on as before locks existed
        return;
      }
      ::close(fd);
      if (e == EWOULDBLOCK)
        throw AlreadyRunning(dir + ": already running (another breccia process holds " + path_ +
                             "): wait for it to end, or stop it first");
      throw FileError("cannot lock " + path_ + ": " + std::strerror(e));
    }
    struct stat now {};
    if (::stat(path_.c_str(), &now) == 0 && now.st_ino == st.st_ino && now.st_dev == st.st_dev) {
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw FileError("cannot lock " + path_ + ": it keeps being replaced");
}

TestFolderLock::~TestFolderLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no process can lock it in between.
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace breccia
