// A small, fixed CANopen object dictionary (CiA 301 §7.4): entries of index, sub-index,
// data type (1, 2 or 4 bytes, signed or unsigned), access and an allowed value range, with
// the value stored in the entry. A node declares its entries once at construction (the
// capacity is a template parameter, checked) and reads its parameters from here, so a
// write over SDO takes effect at the next use. Entries are kept sorted and found by binary
// search. Reads and writes on behalf of a client (read(), write()) answer an OdResult,
// which od_result.hpp maps to the SDO abort code.
#pragma once

#include "firmware/protocol/od_result.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::protocol {

enum class OdType : std::uint8_t { kU8, kU16, kU32, kI8, kI16, kI32 };
enum class OdAccess : std::uint8_t { kReadOnly, kReadWrite, kWriteOnly, kConst };

constexpr std::size_t od_size(OdType t) {
  switch (t) {
    case OdType::kU8:
    case OdType::kI8:
      return 1;
    case OdType::kU16:
    case OdType::kI16:
      return 2;
    case OdType::kU32:
    case OdType::kI32:
      return 4;
  }
  return 4;
}

constexpr bool od_signed(OdType t) {
  return t == OdType::kI8 || t == OdType::kI16 || t == OdType::kI32;
}

struct OdEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  OdType type = OdType::kU8;
  OdAccess access = OdAccess::kReadOnly;
  std::int64_t min = 0;
  std::int64_t max = 0;
  std::int64_t value = 0;
};

// Raw little-endian bytes <-> value of a type (sign-extended for the signed types).
constexpr std::int64_t od_from_raw(OdType t, std::uint32_t raw) {
  switch (t) {
    case OdType::kI8:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(raw & 0xFFU));
    case OdType::kI16:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(raw & 0xFFFFU));
    case OdType::kI32:
      return static_cast<std::int32_t>(raw);
    case OdType::kU8:
      return raw & 0xFFU;
    case OdType::kU16:
      return raw & 0xFFFFU;
    case OdType::kU32:
      return raw;
  }
  return raw;
}

constexpr std::uint32_t od_to_raw(OdType t, std::int64_t v) {
  const auto bits = static_cast<std::uint64_t>(v);
  switch (od_size(t)) {
    case 1:
      return static_cast<std::uint32_t>(bits & 0xFFU);
    case 2:
      return static_cast<std::uint32_t>(bits & 0xFFFFU);
    default:
      return static_cast<std::uint32_t>(bits & 0xFFFFFFFFU);
  }
}

// An upload's answer: the result and, when kOk, the entry's bytes (little-endian) and size.
struct OdRead {
  OdResult result = OdResult::kOk;
  std::uint32_t raw = 0;
  std::size_t bytes = 0;
};

template <std::size_t Capacity>
class ObjectDictionary {
 public:
  // Declares an entry; false if full or the (index, sub) exists (a node's set-up bug, which
  // its constructor turns into a failed self-test).
  bool add(const OdEntry& e) {
    if (count_ >= Capacity || find(e.index, e.sub) != nullptr || e.min > e.max) {
      ok_ = false;
      return false;
    }
    // Kept sorted by (index, sub): a node looks objects up every cycle (binary search).
    std::size_t k = count_;
    for (; k > 0 && key(entries_[k - 1]) > key(e); --k) {
      entries_[k] = entries_[k - 1];
    }
    entries_[k] = e;
    ++count_;
    return true;
  }
  bool ok() const { return ok_; }

  const OdEntry* find(std::uint16_t index, std::uint8_t sub) const {
    const std::size_t k = locate(index, sub);
    return k < count_ ? &entries_[k] : nullptr;
  }
  bool has_index(std::uint16_t index) const {
    for (std::size_t k = 0; k < count_; ++k) {
      if (entries_[k].index == index) {
        return true;
      }
    }
    return false;
  }

  // The node's own access (no access rights applied; range still enforced on set).
  std::int64_t get(std::uint16_t index, std::uint8_t sub = 0) const {
    const OdEntry* e = find(index, sub);
    return e != nullptr ? e->value : 0;
  }
  bool set(std::uint16_t index, std::uint8_t sub, std::int64_t v) {
    OdEntry* e = find_entry(index, sub);
    return e != nullptr && store(*e, v) == OdResult::kOk;
  }

  // A client's upload: the entry's value as its bytes, unless it is missing or write-only.
  OdRead read(std::uint16_t index, std::uint8_t sub) const {
    const OdEntry* e = find(index, sub);
    if (e == nullptr) {
      return {missing(index), 0, 0};
    }
    if (e->access == OdAccess::kWriteOnly) {
      return {OdResult::kWriteOnly, 0, 0};
    }
    return {OdResult::kOk, od_to_raw(e->type, e->value), od_size(e->type)};
  }

  // A client's download of `raw` (little-endian, only the entry's size is used), checked in
  // the order CiA 301 clients see: existence, access, the size the client indicated
  // (`indicated_bytes`, 0 when it indicated none), the node's consent (`allowed`), range.
  OdResult write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw,
                 std::size_t indicated_bytes, bool allowed) {
    OdEntry* e = find_entry(index, sub);
    if (e == nullptr) {
      return missing(index);
    }
    if (e->access == OdAccess::kReadOnly || e->access == OdAccess::kConst) {
      return OdResult::kReadOnly;
    }
    const std::size_t want = od_size(e->type);
    if (indicated_bytes != 0 && indicated_bytes != want) {
      return indicated_bytes > want ? OdResult::kLengthTooHigh : OdResult::kLengthTooLow;
    }
    if (!allowed) {
      return OdResult::kDeviceState;
    }
    return store(*e, od_from_raw(e->type, raw));
  }

  std::size_t size() const { return count_; }
  const OdEntry& at(std::size_t k) const { return entries_[k]; }

 private:
  // Every write ends here, so the range is enforced in one place.
  static OdResult store(OdEntry& e, std::int64_t v) {
    if (v > e.max) {
      return OdResult::kValueTooHigh;
    }
    if (v < e.min) {
      return OdResult::kValueTooLow;
    }
    e.value = v;
    return OdResult::kOk;
  }
  OdResult missing(std::uint16_t index) const {
    return has_index(index) ? OdResult::kNoSubIndex : OdResult::kNoObject;
  }
  OdEntry* find_entry(std::uint16_t index, std::uint8_t sub) {
    const std::size_t k = locate(index, sub);
    return k < count_ ? &entries_[k] : nullptr;
  }

  static constexpr std::uint32_t key(const OdEntry& e) { return key(e.index, e.sub); }
  static constexpr std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
    return (static_cast<std::uint32_t>(index) << 8U) | sub;
  }

  std::size_t locate(std::uint16_t index, std::uint8_t sub) const {
    const std::uint32_t wanted = key(index, sub);
    std::size_t lo = 0;
    std::size_t hi = count_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      const std::uint32_t k = key(entries_[mid]);
      if (k == wanted) {
        return mid;
      }
      if (k < wanted) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return count_;
  }

  std::array<OdEntry, Capacity> entries_{};
  std::size_t count_ = 0;
  bool ok_ = true;
};

}  // namespace antsm::protocol
