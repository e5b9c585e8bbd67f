// The `target` HAL backend (MCU skeleton): a CAN medium inside one image, for the images'
// self-tests under QEMU, where no CAN controller is modelled. Each Port behaves like an MCU
// controller, never more forgiving: kTxMailboxes transmit mailboxes (send() refuses when
// all are busy), a receive FIFO of kRxFifo frames (a frame that arrives when it is full is
// lost and counted as an overrun). deliver() is the wire: it moves every pending frame, in
// identifier order (arbitration), to every other port. Fixed capacities, no heap.
//
// Where a real controller plugs in: a chip driver is a class with the same three members
// as Port (send() writes a free TX mailbox's registers, receive() pops the RX FIFO
// registers, status() reads the error counter register) and satisfies hal::CanBus; the
// image's composition root (toolchain/images/*_main.cpp) passes it to the node instead of a
// Port. Nothing else changes: nodes take the bus as a template parameter.
#pragma once

#include "hal/can_bus.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::hal::target {

template <std::size_t kPorts, std::size_t kTxMailboxes = 3, std::size_t kRxFifo = 16>
class MailboxBus {
 public:
  static_assert(kPorts >= 2 && kTxMailboxes >= 1 && kRxFifo >= 1, "a bus needs two ends");

  class Port {
   public:
    SendResult send(const Frame& f) {
      if (f.dlc > 8U || (!f.extended && f.id > 0x7FFU) || f.id > 0x1FFF'FFFFU) {
        return SendResult::kInvalid;
      }
      if (tx_count_ == kTxMailboxes) {
        ++status_.tx_rejected;
        return SendResult::kMailboxesFull;
      }
      tx_[tx_count_++] = f;
      return SendResult::kQueued;
    }
    bool receive(Frame& out) {
      if (rx_count_ == 0) {
        return false;
      }
      out = rx_[rx_head_];
      rx_head_ = (rx_head_ + 1) % kRxFifo;
      --rx_count_;
      return true;
    }
    BusStatus status() const { return status_; }

   private:
    friend class MailboxBus;
    void push_rx(const Frame& f) {
      if (rx_count_ == kRxFifo) {
        ++status_.rx_overruns;
        return;
      }
      rx_[(rx_head_ + rx_count_) % kRxFifo] = f;
      ++rx_count_;
    }
    // Removes and returns the pending frame with the lowest identifier (local arbitration).
    bool pop_best(Frame& out) {
      if (tx_count_ == 0) {
        return false;
      }
      std::size_t best = 0;
      for (std::size_t k = 1; k < tx_count_; ++k) {
        if (tx_[k].id < tx_[best].id) {
          best = k;
        }
      }
      out = tx_[best];
      for (std::size_t k = best + 1; k < tx_count_; ++k) {
        tx_[k - 1] = tx_[k];
      }
      --tx_count_;
      return true;
    }
    bool has_pending() const { return tx_count_ > 0; }
    std::uint32_t best_id() const {
      std::uint32_t id = 0xFFFF'FFFFU;
      for (std::size_t k = 0; k < tx_count_; ++k) {
        id = tx_[k].id < id ? tx_[k].id : id;
      }
      return id;
    }

    std::array<Frame, kTxMailboxes> tx_{};
    std::size_t tx_count_ = 0;
    std::array<Frame, kRxFifo> rx_{};
    std::size_t rx_head_ = 0;
    std::size_t rx_count_ = 0;
    BusStatus status_{};
  };

  Port& port(std::size_t k) { return ports_[k]; }

  // Transmits every pending frame, lowest identifier first across all ports, stamping it
  // with `now_ns`; returns the number of frames that went on the wire.
  std::uint32_t deliver(std::int64_t now_ns) {
    std::uint32_t sent = 0;
    for (;;) {
      std::size_t winner = kPorts;
      for (std::size_t p = 0; p < kPorts; ++p) {
        if (ports_[p].has_pending() &&
            (winner == kPorts || ports_[p].best_id() < ports_[winner].best_id())) {
          winner = p;
        }
      }
      Frame f;
      if (winner == kPorts || !ports_[winner].pop_best(f)) {
        return sent;
      }
      f.timestamp_ns = now_ns;
      for (std::size_t p = 0; p < kPorts; ++p) {
        if (p != winner) {
          ports_[p].push_rx(f);
        }
      }
      ++sent;
      ++frames_;
    }
  }
  std::uint64_t frames() const { return frames_; }

 private:
  std::array<Port, kPorts> ports_{};
  std::uint64_t frames_ = 0;
};

static_assert(CanBus<MailboxBus<2>::Port>);

}  // namespace antsm::hal::target
