// The files a scenario makes the tool read (the scenario's TOML itself, a recorded leader
// trajectory, a delay trace), checked before they are read so that no input can block the
// tool or exhaust its memory:
//  - a regular file (after symbolic links): not a directory, device (/dev/zero), FIFO or
//    socket, which are refused at once, without reading or waiting for a writer;
//  - at most max_bytes (kMaxScenarioFileBytes for a scenario, kMaxDataFileBytes for a data
//    file); a file that grows while it is read is cut off at the limit and refused;
//  - read through DataLines, no line longer than kMaxDataLineChars.
// Errors (DataFileError) name the path, the value found and the limit; the scenario reader
// adds the key that named the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace antsm::sil {

inline constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{1} << 20U;  // 1 MiB
inline constexpr std::uintmax_t kMaxDataFileBytes = std::uintmax_t{64} << 20U;     // 64 MiB
inline constexpr std::size_t kMaxDataLineChars = 4096;

class DataFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A size in bytes as errors show it: "64 MiB", "1.5 GiB", "812 B".
std::string byte_size_text(std::uintmax_t bytes);

// The whole content of path after the checks above; throws DataFileError.
std::string read_data_file(const std::string& path, std::uintmax_t max_bytes);

// The lines of a file's content (without their '\n' or "\r\n"), numbered from 1.
class DataLines {
 public:
  DataLines(std::string_view text, std::string path) : text_(text), path_(std::move(path)) {}

  // The next line, or false at the end; throws DataFileError for a line longer than
  // kMaxDataLineChars.
  bool next(std::string_view& line);
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::string path_;
  std::size_t at_ = 0;
  int number_ = 0;
};

}  // namespace antsm::sil
