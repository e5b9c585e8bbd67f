// Whether a command PDO is a new command of a live master, beyond its CRC and ranges:
//  - the alive counter: CiA 402 leaves controlword bits 11-15 to the manufacturer, and the
//    board takes bits 12-15 as the master's 4-bit counter, one step per command frame. With
//    0x2127 = n > 0 a command is fresh only if the counter moved 1..n steps (mod 16) from the
//    last command received: a repeated frame (a master stuck in a loop, a replay) or a jump
//    beyond n (lost commands, a second sender) is not applied. 0x2127 = 0 (the default, for
//    a standard CiA 402 master that does not count) checks nothing;
//  - the deadline: with the synchronous window 0x1007 > 0 (us, CiA 301 7.5.2.8) a command
//    that arrives later than the window after the last SYNC is not applied: it was computed
//    from a sample older than the next one. The board applies the window to its
//    event-driven commands too, which act on reception.
// A command that is not fresh does not feed the watchdog either: a master whose commands
// stay stale for 0x2120 periods trips it (EMCY 0x8250) as if they were missing, the previous
// target acting until then. The counter costs no bus load: the bits were in the frame.
#pragma once

#include "firmware/math/types.hpp"

#include <cstdint>

namespace antsm::node {

inline constexpr unsigned kAliveShift = 12;
inline constexpr std::uint16_t kAliveMask = 0xF000;
// The feedback's counter: statusword bits 14-15 (manufacturer-specific in CiA 402), one step
// per feedback PDO the board sends; the arm controller refuses a repeated one.
inline constexpr unsigned kFeedbackAliveShift = 14;
inline constexpr std::uint16_t kFeedbackAliveMask = 0xC000;

enum class CommandVerdict : std::uint8_t { kFresh, kRepeated, kSkipped, kLate };

class CommandFreshness {
 public:
  // `max_step`: 0x2127; `late`: past the synchronous window.
  CommandVerdict judge(std::uint16_t controlword, std::uint8_t max_step, bool late) {
    const auto counter = static_cast<std::uint8_t>((controlword & kAliveMask) >> kAliveShift);
    const auto step = static_cast<std::uint8_t>((counter - last_) & 0x0FU);
    const bool first = !synced_;
    synced_ = true;
    last_ = counter;
    if (late) {
      return CommandVerdict::kLate;
    }
    if (max_step == 0 || first) {
      return CommandVerdict::kFresh;
    }
    if (step == 0) {
      return CommandVerdict::kRepeated;
    }
    return step <= max_step ? CommandVerdict::kFresh : CommandVerdict::kSkipped;
  }
  // A boot: the first command after it sets the counter.
  void restart() { synced_ = false; }

 private:
  std::uint8_t last_ = 0;
  bool synced_ = false;
};

// The step of a feedback counter from `before` to `now` (statuswords), 0..3.
constexpr std::uint8_t feedback_alive_step(std::uint16_t before, std::uint16_t now) {
  const unsigned a = (before & kFeedbackAliveMask) >> kFeedbackAliveShift;
  const unsigned b = (now & kFeedbackAliveMask) >> kFeedbackAliveShift;
  return static_cast<std::uint8_t>((b - a) & 0x3U);
}

}  // namespace antsm::node
