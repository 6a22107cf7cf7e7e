#include "talus/mcap/sink.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace talus::mcap {

std::string describe_errno(int err) {
  const char* name = nullptr;
  switch (err) {
    case ENOSPC:
      name = "ENOSPC";
      break;
    case EDQUOT:
      name = "EDQUOT";
      break;
    case EACCES:
      name = "EACCES";
      break;
    case EPERM:
      name = "EPERM";
      break;
    case ENOENT:
      name = "ENOENT";
      break;
    case EROFS:
      name = "EROFS";
      break;
    case EEXIST:
      name = "EEXIST";
      break;
    case EISDIR:
      name = "EISDIR";
      break;
    case ENOTDIR:
      name = "ENOTDIR";
      break;
    case EIO:
      name = "EIO";
      break;
    case EFBIG:
      name = "EFBIG";
      break;
    default:
      break;
  }
  std::string s = std::strerror(err);
  if (name) s += std::string(" (") + name + ")";
  return s;
}

FileSink::FileSink(const std::string& path, bool overwrite) : path_(path) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  int flags = O_WRONLY | O_CREAT | O_CLOEXEC;
  if (!exists || S_ISREG(st.st_mode)) flags |= overwrite ? O_TRUNC : O_EXCL;
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) {
    const int e = errno;
    if (e == EEXIST) throw IoError("cannot create " + path + ": the file exists (recordings are never overwritten)", e);
    throw IoError("cannot create " + path + ": " + describe_errno(e), e);
  }
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSink::write(const uint8_t* data, std::size_t size) {
  if (fd_ < 0) throw IoError("cannot write " + path_ + ": file already closed", EBADF);
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      throw IoError("cannot write " + path_ + ": " + describe_errno(e), e);
    }
    if (n == 0) throw IoError("cannot write " + path_ + ": device accepted no bytes", EIO);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void FileSink::sync() {
  if (fd_ < 0) return;
  if (::fdatasync(fd_) != 0 && errno != EINVAL && errno != EROFS) {
    const int e = errno;
    throw IoError("cannot sync " + path_ + ": " + describe_errno(e), e);
  }
}

void FileSink::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    throw IoError("cannot close " + path_ + ": " + describe_errno(e), e);
  }
}

}  // namespace talus::mcap
