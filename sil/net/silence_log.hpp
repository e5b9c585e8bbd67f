// When each neighbour went silent and when it was heard again (firmware/protocol/agent_inbox.hpp
// "Silence"), for the run's report: observe() once per control period after delivery.
#pragma once

#include "firmware/math/types.hpp"

#include <vector>

namespace antsm::sil {

struct SilenceSpan {
  double silent_s = 0.0;  // last accepted packet + the timeout
  double heard_s = -1.0;  // the next accepted packet's arrival; -1: not heard again
};

class SilenceLog {
 public:
  template <typename Inbox>
  void observe(const Inbox& inbox, TimeNs now) {
    const bool silent = inbox.silent(now);
    if (silent && !silent_) {
      const TimeNs at = inbox.last_heard() + inbox.policy().silence_timeout_ns;
      spans_.push_back(SilenceSpan{static_cast<double>(at) * 1e-9, -1.0});
    } else if (!silent && silent_ && !spans_.empty()) {
      spans_.back().heard_s = static_cast<double>(inbox.last_heard()) * 1e-9;
    }
    silent_ = silent;
  }
  const std::vector<SilenceSpan>& spans() const { return spans_; }

 private:
  std::vector<SilenceSpan> spans_;
  bool silent_ = false;
};

}  // namespace antsm::sil
