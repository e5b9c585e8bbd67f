// The in-process CAN bus of the SIL: several ports share one medium with the behaviour of
// real controllers, never more forgiving. Each port has a finite number of transmit
// mailboxes (send() refuses when all are busy) and a finite receive FIFO (a frame that
// arrives when it is full is lost and counted as an overrun). The medium is advanced in
// virtual time: when idle it arbitrates among the pending frames of all ports by
// identifier (lowest wins, as the dominant bits do on the wire), transmits the winner for
// its exact length in bits (stuff bits counted on the real bit stream, CRC-15 included) at
// the bitrate, and then delivers it to every other port whose acceptance filters pass it,
// stamped with the end-of-frame time. Statistics give the measured bus load.
#pragma once

#include "hal/can_bus.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace antsm::hal::loopback {

struct BusParams {
  double bitrate_bps = 1'000'000.0;
  std::uint32_t tx_mailboxes = 3;  // bxCAN / FDCAN-like
  std::uint32_t rx_fifo = 16;
  std::uint32_t max_filters = 14;
};

struct BusStats {
  std::uint64_t frames = 0;
  std::uint64_t bits = 0;  // including stuff bits and the interframe space
  std::int64_t busy_ns = 0;
  std::int64_t elapsed_ns = 0;  // since the first advance()
  double load() const {
    return elapsed_ns > 0 ? static_cast<double>(busy_ns) / static_cast<double>(elapsed_ns) : 0.0;
  }
};

// Length on the wire of a data or remote frame, with the stuff bits of its actual content
// (SOF to CRC, ISO 11898-1 §10.5), the 13 fixed bits after the CRC and the 3-bit
// interframe space.
std::uint32_t frame_bits(const Frame& f);

class Port final : public CanPort {
 public:
  explicit Port(const BusParams& p);
  SendResult send(const Frame& f) override;
  bool receive(Frame& out) override;
  BusStatus status() const override { return status_; }
  bool set_filters(std::span<const Filter> filters) override;
  // Fault confinement as the controller's error counters would set it (a disturbed
  // transceiver: a test, or the SIL's fault injection). Bus-off sends nothing (kBusOff),
  // receives nothing and abandons its pending frames until set back to error active, the
  // end of its recovery; error passive goes on as before.
  void set_state(BusState s);

  bool accepts(const Frame& f) const;
  bool pending() const { return !tx_.empty(); }
  // The pending frame that wins local arbitration (lowest identifier).
  const Frame& best_pending() const;
  // Moves that frame onto the wire; its mailbox stays busy until transmitted().
  Frame start_best_pending();
  void transmitted() { on_wire_ = false; }
  void deliver(const Frame& f);

 private:
  BusParams params_;
  std::vector<Frame> tx_;  // capacity tx_mailboxes
  std::vector<Frame> rx_;  // ring buffer, capacity rx_fifo
  std::size_t rx_head_ = 0;
  std::size_t rx_count_ = 0;
  std::vector<Filter> filters_;
  BusStatus status_{};
  bool on_wire_ = false;
};

class Bus {
 public:
  explicit Bus(const BusParams& p = {});
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  Bus(Bus&&) = delete;
  Bus& operator=(Bus&&) = delete;
  ~Bus();

  // Set-up only: a new port on this bus (owned by the bus).
  Port& attach();
  // Runs the medium up to `now_ns`: every frame whose transmission ends by then is delivered.
  void advance(std::int64_t now_ns);
  const BusStats& stats() const { return stats_; }
  const BusParams& params() const { return params_; }
  // True when no frame is on the wire and no port has one pending.
  bool idle() const;
  // When the frame now on the wire ends (its delivery time), -1 if none is: the next event
  // of an event-driven composition (frames sent after an advance() start at the next one).
  std::int64_t on_wire_until() const { return sender_ != nullptr ? time_ns_ : -1; }
  // Set-up only: called with every frame as it completes on the wire (stamped with its
  // end-of-frame time), e.g. to write a capture file. Empty: no tap.
  void set_tap(std::function<void(const Frame&)> tap) { tap_ = std::move(tap); }

 private:
  BusParams params_;
  std::vector<std::unique_ptr<Port>> ports_;
  std::int64_t time_ns_ = 0;  // the medium is idle from here (or the frame on it ends here)
  std::int64_t start_ns_ = -1;
  Port* sender_ = nullptr;  // the port whose frame is on the wire
  Frame on_wire_{};
  std::uint32_t on_wire_bits_ = 0;
  std::int64_t on_wire_ns_ = 0;
  BusStats stats_{};
  std::function<void(const Frame&)> tap_;
};

}  // namespace antsm::hal::loopback
