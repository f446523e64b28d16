#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace esplab {

WriteError::WriteError(const std::string& path, const std::string& reason, int error_number)
    : std::runtime_error(path + ": " + reason), path_(path), errno_(error_number) {}

bool WriteError::outOfSpace() const { return errno_ == ENOSPC || errno_ == EDQUOT || errno_ == EFBIG; }

std::string temporaryPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

void commitTemporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw WriteError(path, "cannot rename into place: " + ec.message(), ec.value());
  }
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw WriteError(path, "cannot create its folder: " + ec.message(), ec.value());
  }
  const std::string tmp = temporaryPathFor(path);
  // POSIX calls rather than an ofstream: a stream's failbit loses errno, and "write failed"
  // without "No space left on device" leaves the user guessing.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw WriteError(path, std::string("cannot open for writing: ") + std::strerror(err), err);
  }
  const auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    std::remove(tmp.c_str());
    throw WriteError(path, std::string(what) + std::strerror(err), err);
  };
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write: ");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  // close() is where some file systems (NFS, tmpfs quotas) report a full disk.
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw WriteError(path, std::string("cannot write: ") + std::strerror(err), err);
  }
  commitTemporary(tmp, path);
}

}  // namespace esplab
