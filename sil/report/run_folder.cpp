#include "sil/report/run_folder.hpp"

#include "sil/report/atomic_file.hpp"

#include <fcntl.h>  // AT_FDCWD
#include <unistd.h>

#include <cerrno>
#include <cstdio>  // renameat2, RENAME_EXCHANGE (glibc, _GNU_SOURCE)
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace antsm::sil {

namespace fs = std::filesystem;

namespace {

// "out/x/" and "out/./x" are "out/x": the temporary folder is a sibling, never inside.
fs::path without_trailing_separator(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (!n.has_filename() && n.has_relative_path()) {
    n = n.parent_path();
  }
  return n;
}

fs::path sibling(const fs::path& target, const std::string& tag) {
  fs::path p = target;
  p += "." + tag + "." + std::to_string(::getpid());
  return p;
}

// Every file and folder below dir, then dir itself.
void sync_tree(const fs::path& dir) {
  std::vector<fs::path> folders;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_directory()) {
      folders.push_back(e.path());
    } else if (e.is_regular_file()) {
      sync_to_disk(e.path());
    }
  }
  for (const auto& f : folders) {
    sync_to_disk(f);
  }
  sync_to_disk(dir);
}

std::string rename_error(const fs::path& from, const fs::path& to, int err) {
  return "cannot move " + from.string() + " to " + to.string() + ": " + std::strerror(err);
}

// target exists: swap it with staging in one step, so target is never absent; staging then
// holds the old folder.
void exchange(const fs::path& staging, const fs::path& target) {
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    return;
  }
  const int err = errno;
  if (err != EINVAL && err != ENOSYS) {
    throw std::runtime_error(rename_error(staging, target, err));
  }
  // No RENAME_EXCHANGE on this file system: the old folder moves aside, the new one in.
  const fs::path old = sibling(target, "old");
  if (::rename(target.c_str(), old.c_str()) != 0) {
    throw std::runtime_error(rename_error(target, old, errno));
  }
  if (::rename(staging.c_str(), target.c_str()) != 0) {
    const int e = errno;
    const bool restored = ::rename(old.c_str(), target.c_str()) == 0;
    throw std::runtime_error(rename_error(staging, target, e) +
                             (restored ? "" : "; the earlier folder is now " + old.string()));
  }
  if (::rename(old.c_str(), staging.c_str()) != 0) {
    std::error_code ignored;
    fs::remove_all(old, ignored);
  }
}

}  // namespace

std::string run_folder_refusal(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    return "";
  }
  if (!fs::is_directory(st)) {
    return "is a file, not a folder";
  }
  if (fs::equivalent(dir, fs::current_path(), ec)) {
    return "is the current folder, so it is not replaced";
  }
  if (fs::is_empty(dir, ec) || fs::is_regular_file(dir / "summary.json", ec)) {
    return "";
  }
  return "is a folder but not an earlier run's (it holds no summary.json), so it is not replaced";
}

StagedFolder::StagedFolder(const fs::path& target) : target_(without_trailing_separator(target)) {
  if (const std::string why = run_folder_refusal(target_); !why.empty()) {
    throw std::runtime_error("output folder " + target_.string() + " " + why +
                             "; expected a new folder, an empty one or an earlier run's");
  }
  staging_ = sibling(target_, "tmp");
  std::error_code ec;
  fs::remove_all(staging_, ec);  // a crashed process's, which had this process id
  if (target_.has_parent_path()) {
    fs::create_directories(target_.parent_path(), ec);
  }
  if (!fs::create_directory(staging_, ec)) {
    throw std::runtime_error("cannot create the temporary folder " + staging_.string() + " (for " +
                             target_.string() + "): " + ec.message());
  }
}

StagedFolder::~StagedFolder() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void StagedFolder::commit() {
  sync_tree(staging_);
  std::error_code ec;
  const bool replace = fs::exists(fs::symlink_status(target_, ec));
  if (replace) {
    if (const std::string why = run_folder_refusal(target_); !why.empty()) {
      throw std::runtime_error("output folder " + target_.string() + " " + why);
    }
    exchange(staging_, target_);
  } else if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    throw std::runtime_error(rename_error(staging_, target_, errno));
  }
  committed_ = true;
  if (replace) {
    fs::remove_all(staging_, ec);  // now the old folder
  }
  sync_to_disk(target_.has_parent_path() ? target_.parent_path() : ".");
}

}  // namespace antsm::sil
