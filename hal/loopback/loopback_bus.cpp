#include "hal/loopback/loopback_bus.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace antsm::hal::loopback {

namespace {

// Arbitration order: the identifier bits as they appear on the wire. An 11-bit frame
// beats a 29-bit one with the same base identifier (its IDE bit is dominant); a data frame
// beats a remote one of the same identifier (RTR dominant).
std::uint64_t arbitration_key(const Frame& f) {
  const std::uint64_t base = f.extended ? (f.id >> 18U) & 0x7FFU : f.id & 0x7FFU;
  const std::uint64_t ext = f.extended ? f.id & 0x3FFFFU : 0U;
  return (base << 21U) | (static_cast<std::uint64_t>(f.extended) << 20U) | (ext << 1U) |
         static_cast<std::uint64_t>(f.remote);
}

struct BitWriter {
  std::array<std::uint64_t, 2> bits{};  // up to 128 bits, MSB first in order of appending
  std::uint32_t n = 0;
  std::uint16_t crc = 0;
  void put(std::uint32_t value, std::uint32_t width, bool in_crc = true) {
    for (std::uint32_t k = width; k-- > 0;) {
      const bool b = ((value >> k) & 1U) != 0;
      if (in_crc) {  // CRC-15, polynomial 0x4599 (ISO 11898-1 §10.4.2.6)
        const bool top = ((crc >> 14U) & 1U) != 0;
        std::uint32_t next = (static_cast<std::uint32_t>(crc) << 1U) & 0x7FFFU;
        if (b != top) {
          next ^= 0x4599U;
        }
        crc = static_cast<std::uint16_t>(next);
      }
      if (b) {
        bits[n / 64U] |= 1ULL << (63U - (n % 64U));
      }
      ++n;
    }
  }
  bool at(std::uint32_t k) const { return ((bits[k / 64U] >> (63U - (k % 64U))) & 1ULL) != 0; }
};

}  // namespace

std::uint32_t frame_bits(const Frame& f) {
  BitWriter w;
  const std::uint32_t dlc = f.dlc > 8 ? 8U : f.dlc;
  w.put(0, 1);  // SOF
  if (f.extended) {
    w.put((f.id >> 18U) & 0x7FFU, 11);
    w.put(1, 1);  // SRR
    w.put(1, 1);  // IDE
    w.put(f.id & 0x3FFFFU, 18);
    w.put(f.remote ? 1U : 0U, 1);  // RTR
    w.put(0, 2);                   // r1, r0
  } else {
    w.put(f.id & 0x7FFU, 11);
    w.put(f.remote ? 1U : 0U, 1);  // RTR
    w.put(0, 1);                   // IDE
    w.put(0, 1);                   // r0
  }
  w.put(f.dlc & 0x0FU, 4);
  if (!f.remote) {
    for (std::uint32_t k = 0; k < dlc; ++k) {
      w.put(f.data[k], 8);
    }
  }
  w.put(w.crc, 15, false);
  // Stuffing: after five equal bits a complementary bit is inserted (and counts in the run).
  std::uint32_t stuffed = 0;
  std::uint32_t run = 1;
  bool last = w.at(0);
  for (std::uint32_t k = 1; k < w.n; ++k) {
    const bool b = w.at(k);
    if (b == last) {
      if (++run == 5) {
        ++stuffed;
        last = !b;  // the stuff bit starts a new run
        run = 1;
        continue;
      }
    } else {
      run = 1;
    }
    last = b;
  }
  return w.n + stuffed + 10U + 3U;  // CRC delimiter, ACK slot + delimiter, EOF 7; IFS 3
}

Port::Port(const BusParams& p) : params_(p) {
  tx_.reserve(p.tx_mailboxes);
  rx_.resize(p.rx_fifo);
  filters_.reserve(p.max_filters);
}

SendResult Port::send(const Frame& f) {
  if (f.dlc > 8 || f.id > (f.extended ? 0x1FFFFFFFU : 0x7FFU)) {
    return SendResult::kInvalid;
  }
  if (tx_.size() + (on_wire_ ? 1U : 0U) >= params_.tx_mailboxes) {
    ++status_.tx_rejected;
    return SendResult::kMailboxesFull;
  }
  tx_.push_back(f);
  return SendResult::kQueued;
}

bool Port::receive(Frame& out) {
  if (rx_count_ == 0) {
    return false;
  }
  out = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1) % rx_.size();
  --rx_count_;
  return true;
}

bool Port::set_filters(std::span<const Filter> filters) {
  if (filters.size() > params_.max_filters) {
    return false;
  }
  filters_.assign(filters.begin(), filters.end());
  return true;
}

bool Port::accepts(const Frame& f) const {
  if (filters_.empty()) {
    return true;
  }
  return std::any_of(filters_.begin(), filters_.end(), [&](const Filter& flt) {
    return flt.extended == f.extended && (f.id & flt.mask) == (flt.id & flt.mask);
  });
}

const Frame& Port::best_pending() const {
  return *std::min_element(tx_.begin(), tx_.end(), [](const Frame& a, const Frame& b) {
    return arbitration_key(a) < arbitration_key(b);
  });
}

Frame Port::start_best_pending() {
  const auto it = std::min_element(tx_.begin(), tx_.end(), [](const Frame& a, const Frame& b) {
    return arbitration_key(a) < arbitration_key(b);
  });
  const Frame f = *it;
  tx_.erase(it);  // within the reserved capacity: no allocation
  on_wire_ = true;
  return f;
}

void Port::deliver(const Frame& f) {
  if (!accepts(f)) {
    return;
  }
  if (rx_count_ == rx_.size()) {
    ++status_.rx_overruns;
    return;
  }
  rx_[(rx_head_ + rx_count_) % rx_.size()] = f;
  ++rx_count_;
}

Bus::Bus(const BusParams& p) : params_(p) {}
Bus::~Bus() = default;

Port& Bus::attach() {
  ports_.push_back(std::make_unique<Port>(params_));
  return *ports_.back();
}

bool Bus::idle() const {
  return sender_ == nullptr &&
         std::none_of(ports_.begin(), ports_.end(), [](const auto& p) { return p->pending(); });
}

void Bus::advance(std::int64_t now_ns) {
  if (start_ns_ < 0) {
    start_ns_ = now_ns;
    time_ns_ = now_ns;
  }
  for (;;) {
    if (sender_ != nullptr) {
      if (time_ns_ > now_ns) {
        break;  // still on the wire
      }
      on_wire_.timestamp_ns = time_ns_;
      sender_->transmitted();
      if (tap_) {
        tap_(on_wire_);
      }
      for (auto& p : ports_) {
        if (p.get() != sender_) {
          p->deliver(on_wire_);
        }
      }
      stats_.frames += 1;
      stats_.bits += on_wire_bits_;
      stats_.busy_ns += on_wire_ns_;
      sender_ = nullptr;
      continue;
    }
    // Idle: arbitration among the frames queued by now (they were sent at or before the
    // previous advance, when the idle period began).
    Port* winner = nullptr;
    for (auto& p : ports_) {
      if (p->pending() && (winner == nullptr || arbitration_key(p->best_pending()) <
                                                    arbitration_key(winner->best_pending()))) {
        winner = p.get();
      }
    }
    if (winner == nullptr) {
      time_ns_ = std::max(time_ns_, now_ns);
      break;
    }
    on_wire_ = winner->start_best_pending();
    on_wire_bits_ = frame_bits(on_wire_);
    const auto duration =
        static_cast<std::int64_t>(std::llround(1e9 * on_wire_bits_ / params_.bitrate_bps));
    sender_ = winner;
    on_wire_ns_ = duration;
    time_ns_ += duration;
  }
  stats_.elapsed_ns = now_ns - start_ns_;
}

}  // namespace antsm::hal::loopback
