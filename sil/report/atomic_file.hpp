// Output files that are either complete or absent: data goes to a temporary file next to the
// target (TARGET.tmp.<pid>), which is fsynced and renamed over the target only after a
// successful flush, and the folder is fsynced after the rename. A crash or error mid-write
// leaves the previous file (if any) untouched and no partial file behind.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace antsm::sil {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) = delete;
  AtomicFile& operator=(AtomicFile&&) = delete;

  std::ofstream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return tmp_; }

  // Flushes, closes, syncs and renames into place; throws std::runtime_error naming the file.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes text to path atomically.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

// Renames a finished temporary file over its target; throws std::runtime_error naming both.
void rename_into_place(const std::filesystem::path& temporary, const std::filesystem::path& target);

// fsync of a file or a folder (its entries); throws std::runtime_error naming the path.
void sync_to_disk(const std::filesystem::path& path);

}  // namespace antsm::sil
