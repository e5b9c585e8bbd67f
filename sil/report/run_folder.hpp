// A run's output folder, complete or absent: the outputs are written into a sibling
// temporary folder (DIR.tmp.<pid>), every file and folder in it is fsynced, and only then
// does it take DIR's place (the parent folder fsynced after). A run that fails or is
// interrupted leaves no temporary folder and DIR as it was.
//
// The replacement rule: an existing DIR is replaced when it is empty or an earlier run's
// folder (it holds summary.json), so re-running into the same folder works; the new folder
// and the old one are exchanged in one step (renameat2 RENAME_EXCHANGE; where the file system
// lacks it, two renames) and the old one is removed after. Any other DIR (a file, a folder of
// something else, such as a home folder given as --out by mistake) is refused.
#pragma once

#include <filesystem>
#include <string>

namespace antsm::sil {

// Empty when dir may become a run folder (absent, empty, or an earlier run's folder), else
// why not ("is a file, not a folder", "is a folder that is not a run's (no summary.json)").
std::string run_folder_refusal(const std::filesystem::path& dir);

class StagedFolder {
 public:
  // Creates the temporary folder beside target; throws std::runtime_error naming target when
  // target may not be replaced (run_folder_refusal) or the temporary folder cannot be made.
  explicit StagedFolder(const std::filesystem::path& target);
  ~StagedFolder();  // removes the temporary folder unless commit() succeeded
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  StagedFolder(StagedFolder&&) = delete;
  StagedFolder& operator=(StagedFolder&&) = delete;

  // Where the outputs go until commit().
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }

  // Syncs the temporary folder's contents and puts it in target's place; throws
  // std::runtime_error naming both on failure (target then unchanged).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace antsm::sil
