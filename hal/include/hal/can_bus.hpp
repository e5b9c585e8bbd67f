// The CAN bus as a node sees it: non-blocking send into a finite set of transmit mailboxes,
// non-blocking receive from a finite FIFO, acceptance filters, the controller's error state
// and receive time stamps. Nodes take a CanBus as a template parameter (the concept) on
// their fast path; wiring code may use the virtual CanPort. Frame is the wire-exact frame
// the firmware's protocol layer uses (firmware/protocol/can_frame.hpp).
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <span>

namespace antsm::hal {

struct Frame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, 8> data{};
  bool extended = false;
  bool remote = false;
  std::int64_t timestamp_ns = 0;  // receive time (controller or kernel), 0 if unknown
};

// Equal on the wire: identifier, format, DLC and the DLC data bytes (not the time stamp).
constexpr bool operator==(const Frame& a, const Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.extended != b.extended || a.remote != b.remote) {
    return false;
  }
  for (std::uint32_t k = 0; k < a.dlc && k < 8U; ++k) {
    if (a.data[k] != b.data[k]) {
      return false;
    }
  }
  return true;
}

// ISO 11898-1 fault confinement.
enum class BusState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff };

struct BusStatus {
  BusState state = BusState::kErrorActive;
  std::uint8_t tx_errors = 0;     // transmit error counter
  std::uint8_t rx_errors = 0;     // receive error counter
  std::uint32_t rx_overruns = 0;  // frames lost because the receive FIFO was full
  std::uint32_t tx_rejected = 0;  // send() refused because every mailbox was busy
};

struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // a frame passes if (frame.id & mask) == (id & mask)
  bool extended = false;
};

enum class SendResult : std::uint8_t { kQueued, kMailboxesFull, kBusOff, kInvalid };

template <typename B>
concept CanBus = requires(B& b, const Frame& f, Frame& out) {
  { b.send(f) } -> std::same_as<SendResult>;
  { b.receive(out) } -> std::same_as<bool>;  // false: FIFO empty
  { b.status() } -> std::convertible_to<BusStatus>;
};

// The same contract behind a virtual interface, for set-up and wiring.
class CanPort {
 public:
  CanPort() = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;
  CanPort(CanPort&&) = delete;
  CanPort& operator=(CanPort&&) = delete;
  virtual ~CanPort() = default;

  virtual SendResult send(const Frame& f) = 0;
  virtual bool receive(Frame& out) = 0;
  virtual BusStatus status() const = 0;
  // Replaces the acceptance filters (none: accept all); false if more than the hardware has.
  virtual bool set_filters(std::span<const Filter> filters) = 0;
};

}  // namespace antsm::hal
