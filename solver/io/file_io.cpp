#include "solver/io/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace grt {
namespace {

[[noreturn]] void fail_with_errno(const std::string& path, const std::string& what, int error) {
  throw FileError(path + ": " + what + ": " + std::strerror(error));
}

/// Closes a POSIX file descriptor when it goes out of scope.
class Descriptor {
 public:
  Descriptor(const std::string& path, int flags, mode_t mode = 0) : fd_(::open(path.c_str(), flags, mode)) {
    if (fd_ < 0) fail_with_errno(path, "cannot open", errno);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  /// Closes now; close() is where some file systems (NFS) report a failed write.
  void close(const std::string& path) {
    const int status = ::close(fd_);
    fd_ = -1;
    if (status != 0) fail_with_errno(path, "cannot close", errno);
  }

 private:
  int fd_;
};

void write_all(const Descriptor& file, const std::string& path, const char* bytes, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(file.get(), bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written < 0) fail_with_errno(path, "cannot write", errno);
    bytes += written;
    size -= std::size_t(written);
  }
}

void sync(const Descriptor& file, const std::string& path) {
  if (::fsync(file.get()) != 0) fail_with_errno(path, "cannot sync", errno);
}

std::string directory_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

void write_file_atomically(const std::string& path, const void* bytes, std::size_t size, Durability durability) {
  const std::string temporary = path + ".tmp";
  try {
    Descriptor file(temporary, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    write_all(file, temporary, static_cast<const char*>(bytes), size);
    if (durability == Durability::synced) sync(file, temporary);  // the data reaches the disk before the rename
    file.close(temporary);
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
      fail_with_errno(path, "cannot rename " + temporary + " to it", errno);
  } catch (...) {
    remove_file_quietly(temporary);
    throw;
  }
  if (durability == Durability::synced) {
    const std::string directory = directory_of(path);
    sync(Descriptor(directory, O_RDONLY | O_DIRECTORY | O_CLOEXEC), directory);  // the rename itself
  }
}

void check_can_create(const std::string& path, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ignored;
  const fs::file_status status = fs::symlink_status(path, ignored);
  if (fs::is_directory(status)) throw FileError(path + ": is a directory");
  if (!overwrite && fs::exists(status))
    throw FileError(path + ": exists; use --force to overwrite it (nothing was changed)");
  const fs::path directory = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(directory, ignored))
    throw FileError(path + ": cannot create it: its directory " + directory.string() + " does not exist");
  const std::string probe = path + ".probe";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno != EEXIST)
    throw FileError(path + ": cannot create a file in " + directory.string() + ": " + std::strerror(errno));
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

void remove_file_quietly(const std::string& path) noexcept {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

}  // namespace grt
