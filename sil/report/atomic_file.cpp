#include "sil/report/atomic_file.hpp"

#include <unistd.h>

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
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) {
    throw std::runtime_error("cannot move " + tmp_.string() + " to " + target_.string() + ": " +
                             ec.message());
  }
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace antsm::sil
