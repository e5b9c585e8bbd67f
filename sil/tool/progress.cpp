#include "sil/tool/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <iostream>

namespace antsm::sil {

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (drawn_) {
    std::cerr << "\r\033[2K" << std::flush;
  }
}

void Progress::update(double fraction, const std::string& detail) {
  if (!enabled_) {
    return;
  }
  const std::scoped_lock lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(100)) {
    return;
  }
  last_ = now;
  constexpr int kWidth = 30;
  const auto filled = static_cast<int>(std::lround(fraction * kWidth));
  std::string bar(static_cast<std::size_t>(kWidth), ' ');
  for (int i = 0; i < filled && i < kWidth; ++i) {
    bar[static_cast<std::size_t>(i)] = '=';
  }
  std::cerr << "\r\033[2K" << label_ << " [" << bar << "] " << static_cast<int>(100.0 * fraction)
            << "% " << detail << std::flush;
  drawn_ = true;
}

}  // namespace antsm::sil
