// Files that a crash cannot leave half written: the bytes go to a temporary file beside the
// target, which is flushed to disk (fsync), renamed over the target, and the directory flushed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

namespace fullcycle::agents {

// Throws std::runtime_error "<file>: <what failed>: <reason>" on any error (a full disk, a
// size limit, no permission); the temporary file is then removed and the target left as it was.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const void* data, std::size_t size);
  // fsync, rename over the target, fsync of the directory.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  int fd_ = -1;
};

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// Flushes an existing file's data to disk (fsync). Throws std::runtime_error on failure.
void SyncFile(const std::filesystem::path& path);

}  // namespace fullcycle::agents
