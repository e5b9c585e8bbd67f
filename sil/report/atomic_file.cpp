#include "sil/report/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <stdexcept>
#include <system_error>

namespace antsm::sil {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  if (target_.has_parent_path()) {
    std::filesystem::create_directories(target_.parent_path());
  }
  tmp_ = target_;
  tmp_ += ".tmp." + std::to_string(::getpid());
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error("cannot create " + tmp_.string() + " (for " + target_.string() + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) {
    throw std::runtime_error("write failed for " + target_.string());
  }
  out_.close();
  sync_to_disk(tmp_);
  rename_into_place(tmp_, target_);
  committed_ = true;
  sync_to_disk(target_.has_parent_path() ? target_.parent_path() : ".");
}

void rename_into_place(const std::filesystem::path& temporary,
                       const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    throw std::runtime_error("cannot move " + temporary.string() + " to " + target.string() + ": " +
                             ec.message());
  }
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

void sync_to_disk(const std::filesystem::path& path) {
  // O_RDONLY: Linux syncs a file's data through any descriptor, and a folder opens no other way.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg,hicpp-vararg): open(2) is variadic
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) {
      ::close(fd);
    }
    throw std::runtime_error("cannot sync " + path.string() + " to disk: " + std::strerror(err));
  }
  ::close(fd);
}

}  // namespace antsm::sil
