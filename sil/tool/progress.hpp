// A progress bar on stderr for runs and sweeps: shown only when stderr is a terminal and the
// work has taken more than a second, redrawn at most 10 times a second, erased at the end.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace antsm::sil {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  Progress(Progress&&) = delete;
  Progress& operator=(Progress&&) = delete;

  // fraction in [0, 1]; detail is shown after the percentage (e.g. "4.5/10 s, 52x").
  void update(double fraction, const std::string& detail = "");

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::mutex mutex_;
};

}  // namespace antsm::sil
