#include "hal/loopback/loopback_bus.hpp"

#include <algorithm>
#include <array>
#include <bit>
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

// CRC-15 of ISO 11898-1 §10.4.2.6 (polynomial 0x4599, register cleared), eight bits at a
// time: entry i is the register after shifting the byte i in from a cleared register.
constexpr std::array<std::uint16_t, 256> make_crc15_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i << 7U;
    for (int k = 0; k < 8; ++k) {
      crc = (crc & 0x4000U) != 0 ? ((crc << 1U) ^ 0x4599U) & 0x7FFFU : (crc << 1U) & 0x7FFFU;
    }
    t[i] = static_cast<std::uint16_t>(crc);
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kCrc15 = make_crc15_table();

std::uint32_t crc15_byte(std::uint32_t crc, std::uint32_t byte) {
  return ((crc << 8U) & 0x7FFFU) ^ kCrc15[((crc >> 7U) ^ byte) & 0xFFU];
}

// The bits from SOF to the end of the CRC sequence, first bit at the MSB of word 0.
struct Bits {
  std::array<std::uint64_t, 2> w{};
  std::uint32_t n = 0;
  void put(std::uint64_t value, std::uint32_t width) {  // width <= 64, n + width <= 128
    const std::uint32_t word = n / 64U;
    const std::uint32_t room = 64U - n % 64U;
    if (width <= room) {
      w[word] |= value << (room - width);
    } else {
      w[word] |= value >> (width - room);
      w[word + 1U] |= value << (64U - (width - room));
    }
    n += width;
  }
  // The 64 bits from bit k on (zeros past the end).
  std::uint64_t from(std::uint32_t k) const {
    if (k >= 128U) {
      return 0;
    }
    if (k >= 64U) {
      return w[1] << (k - 64U);
    }
    return k == 0 ? w[0] : (w[0] << k) | (w[1] >> (64U - k));
  }
};

// Stuff bits (ISO 11898-1 §10.5): after five equal bits a complementary bit is inserted,
// and it counts in the next run. The transmitter's state is the value of the last bit on
// the wire and how many equal bits end there (1-4; the fifth is answered by the stuff bit at
// once): 8 states, index 4 * value + count - 1.
struct Stuffer {
  std::uint32_t value = 1;  // before SOF (0): as after a recessive bit, so SOF starts a run
  std::uint32_t count = 1;
  std::uint32_t stuffed = 0;
  constexpr void bit(std::uint32_t b) {
    if (b == value && ++count == 5) {
      ++stuffed;
      value = b ^ 1U;
      count = 1;
    } else if (b != value) {
      value = b;
      count = 1;
    }
  }
};

// Eight bits at a time: entry [state][byte] is the state after the byte (bits 0-2) and the
// stuff bits it needed (bits 3-4).
constexpr std::array<std::array<std::uint8_t, 256>, 8> make_stuff_table() {
  std::array<std::array<std::uint8_t, 256>, 8> t{};
  for (std::uint32_t state = 0; state < 8; ++state) {
    for (std::uint32_t byte = 0; byte < 256; ++byte) {
      Stuffer s{state / 4U, state % 4U + 1U, 0};
      for (int k = 7; k >= 0; --k) {
        s.bit((byte >> static_cast<std::uint32_t>(k)) & 1U);
      }
      t[state][byte] = static_cast<std::uint8_t>((4U * s.value + s.count - 1U) | (s.stuffed << 3U));
    }
  }
  return t;
}
constexpr auto kStuff = make_stuff_table();

std::uint32_t stuff_bits(const Bits& b) {
  std::uint32_t state = 4;  // value 1, count 1
  std::uint32_t stuffed = 0;
  std::uint32_t k = 0;
  for (; k + 8U <= b.n; k += 8U) {
    const std::uint8_t e = kStuff[state][static_cast<std::size_t>(b.from(k) >> 56U)];
    state = e & 7U;
    stuffed += static_cast<std::uint32_t>(e) >> 3U;
  }
  Stuffer s{state / 4U, state % 4U + 1U, stuffed};
  for (const std::uint64_t rest = b.from(k); k < b.n; ++k) {
    s.bit(static_cast<std::uint32_t>(rest >> (63U - (k % 8U))) & 1U);
  }
  return s.stuffed;
}

}  // namespace

std::uint32_t frame_bits(const Frame& f) {
  const std::uint32_t dlc = f.dlc > 8 ? 8U : f.dlc;
  const std::uint32_t data_bytes = f.remote ? 0U : dlc;
  // Arbitration and control fields, SOF (0) first. The CRC takes them padded with leading
  // zeros to whole bytes: zeros shifted into a cleared register leave it cleared.
  std::uint64_t head = 0;
  std::uint32_t head_bits = 0;
  const std::uint64_t rtr = f.remote ? 1U : 0U;
  if (f.extended) {  // SOF, base id 11, SRR 1, IDE 1, id extension 18, RTR, r1, r0, DLC 4
    head = (static_cast<std::uint64_t>((f.id >> 18U) & 0x7FFU) << 27U) | (3ULL << 25U) |
           (static_cast<std::uint64_t>(f.id & 0x3FFFFU) << 7U) | (rtr << 6U) | (f.dlc & 0x0FU);
    head_bits = 39;
  } else {  // SOF, id 11, RTR, IDE 0, r0, DLC 4
    head = (static_cast<std::uint64_t>(f.id & 0x7FFU) << 7U) | (rtr << 6U) | (f.dlc & 0x0FU);
    head_bits = 19;
  }
  std::uint32_t crc = 0;
  for (std::uint32_t k = (head_bits + 7U) / 8U; k-- > 0;) {
    crc = crc15_byte(crc, static_cast<std::uint32_t>((head >> (8U * k)) & 0xFFU));
  }
  Bits b;
  b.put(head, head_bits);
  for (std::uint32_t k = 0; k < data_bytes; ++k) {
    crc = crc15_byte(crc, f.data[k]);
    b.put(f.data[k], 8);
  }
  b.put(crc, 15);
  return b.n + stuff_bits(b) + 10U + 3U;  // CRC delimiter, ACK slot + delimiter, EOF 7; IFS 3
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
  if (status_.state == BusState::kBusOff) {
    return SendResult::kBusOff;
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

void Port::set_state(BusState s) {
  status_.state = s;
  constexpr std::uint8_t kPassive = 128;  // ISO 11898-1: error passive from 128, bus-off 256
  status_.tx_errors =
      s == BusState::kErrorActive ? 0 : (s == BusState::kErrorPassive ? kPassive : 255);
  if (s == BusState::kBusOff) {
    tx_.clear();  // a bus-off controller abandons what it had to send
  }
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
  if (!accepts(f) || status_.state == BusState::kBusOff) {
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
