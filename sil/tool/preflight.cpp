#include "sil/tool/preflight.hpp"

#include "sil/report/run_folder.hpp"
#include "sil/tool/exit_codes.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace antsm::sil {

namespace fs = std::filesystem;

namespace {

// Absolute, normalised, without a trailing separator.
fs::path normal(const fs::path& path) {
  fs::path n = fs::absolute(path).lexically_normal();
  if (!n.has_filename() && n.has_relative_path()) {
    n = n.parent_path();
  }
  return n;
}

// The folder dir is or would be created in: dir itself when it exists, else its nearest
// existing ancestor.
fs::path nearest_existing(const fs::path& dir) {
  fs::path p = normal(dir);
  std::error_code ec;
  while (!fs::exists(fs::status(p, ec)) && p.has_relative_path()) {
    p = p.parent_path();
  }
  return p;
}

// Throws unless dir is, or can be created as, a folder this process may write in.
void check_writable(const std::string& option, const fs::path& shown, const fs::path& dir) {
  const fs::path p = nearest_existing(dir);
  const bool itself = p == normal(shown);
  const std::string head = option + " " + shown.string() + ": ";
  std::error_code ec;
  if (!fs::is_directory(p, ec)) {
    throw Rejected(
        head + (itself ? p.string() + " is a file, not a folder"
                       : "cannot create the folder: " + p.string() + " is a file, not a folder"));
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    throw Rejected(head +
                   (itself ? "the folder " + p.string() + " is not writable (" + why + ")"
                           : "cannot create the folder in " + p.string() + " (" + why + ")") +
                   "; expected a folder this user may write in");
  }
}

fs::path parent_of(const fs::path& path) {
  const fs::path abs = normal(path);
  return abs.has_relative_path() ? abs.parent_path() : abs;
}

}  // namespace

void check_output_folder(const std::string& option, const fs::path& dir) {
  check_writable(option, dir, dir);
}

void check_run_folder(const std::string& option, const fs::path& dir) {
  check_writable(option, dir, parent_of(dir));
  if (const std::string why = run_folder_refusal(dir); !why.empty()) {
    throw Rejected(option + " " + dir.string() + ": " + why +
                   "; expected a new folder, an empty one or an earlier run's (which is "
                   "replaced)");
  }
}

void check_output_file(const std::string& option, const fs::path& file) {
  check_writable(option, file, parent_of(file));
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw Rejected(option + " " + file.string() + ": is a folder; expected a file name");
  }
}

}  // namespace antsm::sil
