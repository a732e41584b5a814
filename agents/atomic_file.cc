// Atomic replacement of a file: temporary file, fsync, rename, fsync of the directory.
#include "agents/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace fullcycle::agents {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const char* what, int error) {
  throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(error));
}

void SyncPath(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) Fail(path, "cannot open", errno);
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0) Fail(path, "fsync failed", error);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) Fail(tmp_, "cannot create", errno);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::Write(const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd_, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) Fail(tmp_, "write failed", written < 0 ? errno : ENOSPC);
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
}

void AtomicFile::Commit() {
  if (::fsync(fd_) != 0) Fail(tmp_, "fsync failed", errno);
  const int closed = ::close(fd_);
  const int error = errno;
  fd_ = -1;
  if (closed != 0) {
    ::unlink(tmp_.c_str());
    Fail(tmp_, "close failed", error);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(tmp_.c_str());
    Fail(path_, "rename failed", rename_error);
  }
  const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : ".";
  SyncPath(dir, O_RDONLY | O_DIRECTORY);
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile file(path);
  file.Write(bytes.data(), bytes.size());
  file.Commit();
}

void SyncFile(const std::filesystem::path& path) { SyncPath(path, O_RDONLY); }

}  // namespace fullcycle::agents
