// A small, fixed CANopen object dictionary (CiA 301 §7.4) of OdEntry (od_entry.hpp). A node
// declares its entries once at construction (the capacity is a template parameter,
// checked), then seals it. Entries are kept sorted and found by binary search. Three ways in:
//  - typed keys (OdKey<T>): get(key) returns a T, the entry's type checked, for set-up and
//    for a node re-reading its parameters;
//  - typed slots (OdSlot<T>, resolved once from a key after seal()): where an entry sits,
//    so a node's fast paths read and publish their process data without a search;
//  - a client's read() and write() (the SDO server's), answered with an OdResult that
//    od_result.hpp maps to the abort code. The node has its say on each through an access
//    policy (may_read, may_write: state rules, CiA 301 rules between objects), asked after
//    the dictionary's own checks of existence, access and size, and before the range; a
//    policy with written(entry) hears of every stored write.
// Constant visible strings (0x1008, 0x100A) are kept as pointers beside the entries.
// revision() moves on every write except publish(): a node caching its parameters reads
// them again when it moved, so a write over SDO takes effect at the next use.
#pragma once

#include "firmware/protocol/od_entry.hpp"
#include "firmware/protocol/od_result.hpp"

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace antsm::protocol {

// An upload's answer: the result and, when kOk, the entry's bytes (little-endian) and size,
// or for a visible string its text (`bytes` long, no terminator sent).
struct OdRead {
  OdResult result = OdResult::kOk;
  std::uint32_t raw = 0;
  std::size_t bytes = 0;
  const char* text = nullptr;
};

// The policy of a node that adds no rules of its own, or refuses every write (`writable`
// false: abort 0x08000022, device state).
struct OdOpenAccess {
  bool writable = true;
  static OdResult may_read(const OdEntry& /*e*/) { return OdResult::kOk; }
  OdResult may_write(const OdEntry& /*e*/, std::int64_t /*v*/) const {
    return writable ? OdResult::kOk : OdResult::kDeviceState;
  }
};

template <typename P>
concept OdAccessPolicy = requires(const P& p, const OdEntry& e, std::int64_t v) {
  { p.may_read(e) } -> std::same_as<OdResult>;
  { p.may_write(e, v) } -> std::same_as<OdResult>;
};

template <std::size_t Capacity>
class ObjectDictionary;

// Where one entry sits in a sealed dictionary, with its value's type. Made only by
// ObjectDictionary::slot(); an invalid slot reads 0 and publishes nothing.
template <OdValue T>
class OdSlot {
 public:
  constexpr OdSlot() = default;
  constexpr bool valid() const { return pos_ != kNone; }

 private:
  template <std::size_t Capacity>
  friend class ObjectDictionary;
  static constexpr std::uint16_t kNone = 0xFFFF;
  constexpr explicit OdSlot(std::uint16_t pos) : pos_(pos) {}
  std::uint16_t pos_ = kNone;
};

template <std::size_t Capacity>
class ObjectDictionary {
  static_assert(Capacity < 0xFFFF, "slots hold 16-bit positions");

 public:
  // Declares an entry; false if full, sealed, or the (index, sub) exists (a node's set-up
  // bug, which its constructor turns into a failed self-test).
  bool add(const OdEntry& e, const char* text = nullptr) {
    const bool is_text = e.type == OdType::kVisibleString;
    if (sealed_ || count_ >= Capacity || find(e.index, e.sub) != nullptr || e.min > e.max ||
        is_text != (text != nullptr) || (is_text && text_count_ >= kMaxTexts)) {
      ok_ = false;
      return false;
    }
    if (is_text) {
      texts_[text_count_++] = {e.index, e.sub, text};
    }
    // Kept sorted by (index, sub) for the binary search of keys and client requests.
    std::size_t k = count_;
    for (; k > 0 && sort_key(entries_[k - 1]) > sort_key(e); --k) {
      entries_[k] = entries_[k - 1];
    }
    entries_[k] = e;
    ++count_;
    return true;
  }
  bool ok() const { return ok_; }
  // No entries after this, so the positions slots point at never move.
  void seal() { sealed_ = true; }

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

  // A range that follows another object (0x6071's follows 0x6072): the node moves it, within
  // the type's range; a value outside the new range goes to its nearer end.
  bool set_range(std::uint16_t index, std::uint8_t sub, std::int64_t min, std::int64_t max) {
    OdEntry* e = find_entry(index, sub);
    if (e == nullptr || min > max || min < od_type_min(e->type) || max > od_type_max(e->type)) {
      return false;
    }
    e->min = min;
    e->max = max;
    e->value = e->value < min ? min : (e->value > max ? max : e->value);
    ++revision_;
    return true;
  }

  // Typed, by key (a search). get() answers 0 if there is no entry of that key and type.
  template <OdValue T>
  bool holds(OdKey<T> key) const {
    const OdEntry* e = find(key.index, key.sub);
    return e != nullptr && e->type == od_type_of<T>();
  }
  template <OdValue T>
  T get(OdKey<T> key) const {
    const OdEntry* e = find(key.index, key.sub);
    return e != nullptr && e->type == od_type_of<T>() ? narrow<T>(e->value) : T{};
  }
  template <OdValue T>
  OdResult set(OdKey<T> key, std::type_identity_t<T> v) {
    OdEntry* e = find_entry(key.index, key.sub);
    if (e == nullptr) {
      return missing(key.index);
    }
    return e->type == od_type_of<T>() ? store(*e, v) : OdResult::kTypeMismatch;
  }

  // Typed, by slot (no search). A slot is resolved only in a sealed dictionary.
  template <OdValue T>
  OdSlot<T> slot(OdKey<T> key) const {
    const std::size_t k = locate(key.index, key.sub);
    const bool found = sealed_ && k < count_ && entries_[k].type == od_type_of<T>();
    return found ? OdSlot<T>(static_cast<std::uint16_t>(k)) : OdSlot<T>{};
  }
  template <OdValue T>
  T get(OdSlot<T> s) const {
    return in_bounds(s) ? narrow<T>(entries_[s.pos_].value) : T{};
  }
  // The node's own process data (statusword, actual values, the target it was sent): range
  // checked like set(), but no change of configuration, so revision() stays.
  template <OdValue T>
  bool publish(OdSlot<T> s, std::type_identity_t<T> v) {
    if (!in_bounds(s) || in_range(entries_[s.pos_], v) != OdResult::kOk) {
      return false;
    }
    entries_[s.pos_].value = v;
    return true;
  }

  std::uint32_t revision() const { return revision_; }

  // A client's upload: the entry's value as its bytes, unless it is missing, write-only or
  // the node's policy refuses it (no data yet, for instance).
  template <OdAccessPolicy P>
  OdRead read(std::uint16_t index, std::uint8_t sub, const P& policy) const {
    const OdEntry* e = find(index, sub);
    if (e == nullptr) {
      return {missing(index), 0, 0};
    }
    if (e->access == OdAccess::kWriteOnly) {
      return {OdResult::kWriteOnly, 0, 0};
    }
    if (const OdResult r = policy.may_read(*e); r != OdResult::kOk) {
      return {r, 0, 0};
    }
    if (e->type == OdType::kVisibleString) {
      const char* t = text(index, sub);
      return {OdResult::kOk, 0, od_text_length(t), t};
    }
    return {OdResult::kOk, od_to_raw(e->type, e->value), od_size(e->type)};
  }
  OdRead read(std::uint16_t index, std::uint8_t sub) const {
    return read(index, sub, OdOpenAccess{});
  }

  // A client's download of `raw` (little-endian, only the entry's size is used), checked in
  // the order CiA 301 clients see: existence, access, the size the client indicated
  // (`indicated_bytes`, 0 when it indicated none), the node's policy, range.
  template <OdAccessPolicy P>
  OdResult write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw,
                 std::size_t indicated_bytes, const P& policy) {
    if (const OdResult r = prepare_write(index, sub, indicated_bytes); r != OdResult::kOk) {
      return r;
    }
    OdEntry* e = find_entry(index, sub);
    if (e == nullptr) {  // prepare_write found it; kept for the reader and the analyser
      return missing(index);
    }
    const std::int64_t v = od_from_raw(e->type, raw);
    if (const OdResult r = policy.may_write(*e, v); r != OdResult::kOk) {
      return r;
    }
    const OdResult r = store(*e, v);
    // A policy may follow a stored write with the objects that depend on it.
    if constexpr (requires { policy.written(*e); }) {
      if (r == OdResult::kOk) {
        policy.written(*e);
      }
    }
    return r;
  }
  OdResult write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw,
                 std::size_t indicated_bytes, bool allowed) {
    return write(index, sub, raw, indicated_bytes, OdOpenAccess{allowed});
  }

  // Whether a download of `indicated_bytes` (0: not indicated) may start: the checks of
  // write() that do not need the value (a segmented download's initiation).
  OdResult prepare_write(std::uint16_t index, std::uint8_t sub, std::size_t indicated_bytes) const {
    const OdEntry* e = find(index, sub);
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
    return OdResult::kOk;
  }

  // A visible string's text, or nullptr.
  const char* text(std::uint16_t index, std::uint8_t sub) const {
    for (std::size_t k = 0; k < text_count_ && k < kMaxTexts; ++k) {
      if (texts_[k].index == index && texts_[k].sub == sub) {
        return texts_[k].text;
      }
    }
    return nullptr;
  }

  std::size_t size() const { return count_; }
  const OdEntry& at(std::size_t k) const { return entries_[k]; }

 private:
  // count_ <= Capacity always; the second test lets the compiler see the array's bound for
  // an invalid slot too.
  template <OdValue T>
  bool in_bounds(OdSlot<T> s) const {
    return s.pos_ < count_ && s.pos_ < Capacity;
  }
  static OdResult in_range(const OdEntry& e, std::int64_t v) {
    if (v > e.max) {
      return OdResult::kValueTooHigh;
    }
    return v < e.min ? OdResult::kValueTooLow : OdResult::kOk;
  }
  // Every write but publish() ends here.
  OdResult store(OdEntry& e, std::int64_t v) {
    const OdResult r = in_range(e, v);
    if (r == OdResult::kOk) {
      e.value = v;
      ++revision_;
    }
    return r;
  }
  // The one conversion from the stored value to its C++ type; the entry's type was checked.
  template <OdValue T>
  static T narrow(std::int64_t v) {
    return static_cast<T>(v);
  }
  OdResult missing(std::uint16_t index) const {
    return has_index(index) ? OdResult::kNoSubIndex : OdResult::kNoObject;
  }
  OdEntry* find_entry(std::uint16_t index, std::uint8_t sub) {
    const std::size_t k = locate(index, sub);
    return k < count_ ? &entries_[k] : nullptr;
  }

  static constexpr std::uint32_t sort_key(const OdEntry& e) { return sort_key(e.index, e.sub); }
  static constexpr std::uint32_t sort_key(std::uint16_t index, std::uint8_t sub) {
    return (static_cast<std::uint32_t>(index) << 8U) | sub;
  }

  std::size_t locate(std::uint16_t index, std::uint8_t sub) const {
    const std::uint32_t wanted = sort_key(index, sub);
    std::size_t lo = 0;
    std::size_t hi = count_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      const std::uint32_t k = sort_key(entries_[mid]);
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

  struct Text {
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    const char* text = nullptr;
  };
  static constexpr std::size_t kMaxTexts = 4;

  std::array<OdEntry, Capacity> entries_{};
  std::array<Text, kMaxTexts> texts_{};
  std::size_t text_count_ = 0;
  std::size_t count_ = 0;
  std::uint32_t revision_ = 0;
  bool ok_ = true;
  bool sealed_ = false;
};

}  // namespace antsm::protocol
