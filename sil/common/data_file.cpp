#include "sil/common/data_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <sstream>

namespace antsm::sil {

namespace {

std::string kind_of_file(mode_t mode) {
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISCHR(mode)) {
    return "a character device";
  }
  if (S_ISBLK(mode)) {
    return "a block device";
  }
  if (S_ISFIFO(mode)) {
    return "a FIFO (named pipe)";
  }
  if (S_ISSOCK(mode)) {
    return "a socket";
  }
  return "not a regular file";
}

// Closes the descriptor when it goes.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  Descriptor(Descriptor&&) = delete;
  Descriptor& operator=(Descriptor&&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string too_large(const std::string& path, const std::string& size, std::uintmax_t limit) {
  return path + ": " + size + "; expected a file of at most " + byte_size_text(limit) + " (" +
         std::to_string(limit) + " B)";
}

}  // namespace

std::string byte_size_text(std::uintmax_t bytes) {
  constexpr std::array<const char*, 4> kUnits{"B", "KiB", "MiB", "GiB"};
  auto v = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (v >= 1024.0 && unit + 1 < kUnits.size()) {
    v /= 1024.0;
    ++unit;
  }
  std::ostringstream s;
  s.precision(unit == 0 ? 0 : 3);
  s << (unit == 0 ? static_cast<double>(bytes) : v) << " " << kUnits.at(unit);
  return s.str();
}

std::string read_data_file(const std::string& path, std::uintmax_t max_bytes) {
  // What the path names is checked before it is opened (opening a device can have effects of
  // its own) and again once open (it may have been replaced in between).
  struct stat named {};
  if (::stat(path.c_str(), &named) == 0 && !S_ISREG(named.st_mode)) {
    throw DataFileError(path + " is " + kind_of_file(named.st_mode) + "; expected a regular file");
  }
  // O_NONBLOCK: opening a FIFO does not wait for a writer; it is refused below.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg,hicpp-vararg): POSIX open
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    throw DataFileError(path + ": cannot open it (" + std::strerror(errno) + ")");
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw DataFileError(path + ": cannot read its status (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw DataFileError(path + " is " + kind_of_file(st.st_mode) + "; expected a regular file");
  }
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) {
    throw DataFileError(too_large(path, std::to_string(size) + " B", max_bytes));
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  std::array<char, 65536> buf{};
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf.data(), buf.size());
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      throw DataFileError(path + ": read failed (" + std::strerror(errno) + ")");
    }
    if (n == 0) {
      return text;
    }
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      throw DataFileError(too_large(
          path, "more than " + std::to_string(max_bytes) + " B (it grew while read)", max_bytes));
    }
    text.append(buf.data(), static_cast<std::size_t>(n));
  }
}

bool DataLines::next(std::string_view& line) {
  if (at_ >= text_.size()) {
    return false;
  }
  std::size_t end = text_.find('\n', at_);
  end = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(at_, end - at_);
  at_ = end + 1;
  ++number_;
  if (line.ends_with('\r')) {
    line.remove_suffix(1);
  }
  if (line.size() > kMaxDataLineChars) {
    throw DataFileError(path_ + ":" + std::to_string(number_) + ": a line of " +
                        std::to_string(line.size()) + " characters; expected at most " +
                        std::to_string(kMaxDataLineChars));
  }
  return true;
}

}  // namespace antsm::sil
