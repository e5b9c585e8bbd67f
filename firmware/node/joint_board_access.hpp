// The joint board's rules for a client's reads and writes (its access policy, see
// object_dictionary.hpp), beyond each object's type, access and range:
//  - while the drive is enabled (torque may flow) nothing but the controlword 0x6040 is
//    written: 0x08000022;
//  - 0x1003:00 takes only 0, which clears the error history; an entry beyond the number of
//    errors has no data (0x08000024), as CANopenNode answers;
//  - COB-IDs (CiA 301 7.5.2): an 11-bit identifier outside the restricted set, bit 29
//    (29-bit identifiers) never; 0x1005 bit 30 never (the board does not produce SYNC);
//    a PDO's or the EMCY's identifier changes only while its bit 31 (not valid) is set, so a
//    master disables a PDO before moving it (0x06090030 otherwise);
//  - a PDO mapping (CiA 301 7.5.2.36) changes only while the PDO is not valid (0x06010000),
//    an entry only while the number of mapped objects is 0 (0x06010000), each entry must
//    name an object of the dictionary that may be mapped, with its length, writable for the
//    RPDO and readable for the TPDO, or a dummy (RPDO only; 0x06040041), and the number of objects
//    is accepted only if the entries fit 64 bits (0x06040042) and form a layout the board's codecs
//    implement (0x06040043): for the command PDO three INT16 slots, one of them 0x6071 (its
//    position becomes 0x2124), the others the dummy 0x0003, then 0x6040; for the feedback PDO
//    exactly 0x6064, 0x2110, 0x6041;
//  - a TPDO made valid must forbid RTR (bit 30 set): the board answers no remote frame;
//  - the command slot 0x2124 rewrites the RPDO mapping: only while a mapping could be written
//    (0x06010000);
//  - the RPDO transmission types 241-253 are reserved (0x06090030);
//  - the drive's limits 0x6072, 0x6076, 0x607D and 0x608F against the hardware rating and
//    each other (joint_board_limits.hpp);
//  - the event timer 0x1400:05 sets the watchdog 0x2120 to the longest that trips within
//    it: at least one SYNC period more than one period (0x06090032 below), at most 255; a
//    cycle period 0x1006 that would take 0x2120 out of 1..255 is refused (0x06040043).
#pragma once

#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/node/joint_board_limits.hpp"
#include "firmware/protocol/error_history.hpp"
#include "firmware/protocol/od_result.hpp"

#include <array>
#include <cstdint>

namespace antsm::node {

using protocol::OdResult;

// CiA 301 7.3.5 restricted CAN-IDs: NMT, the node-specific ranges of SDO and NMT error
// control, and LSS; a PDO, SYNC or EMCY identifier may not be one.
constexpr bool restricted_can_id(std::uint32_t id) {
  return id == 0x000 || (id >= 0x001 && id <= 0x07F) || (id >= 0x101 && id <= 0x180) ||
         (id >= 0x581 && id <= 0x5FF) || (id >= 0x601 && id <= 0x67F) ||
         (id >= 0x6E0 && id <= 0x6FF) || (id >= 0x701 && id <= 0x7FF);
}

enum class CobRole : std::uint8_t { kSync, kEmcy, kRpdo, kTpdo };

// A COB-ID write `v` over the present value `now`.
constexpr OdResult check_cob_id(CobRole role, std::uint32_t now, std::uint32_t v) {
  const std::uint32_t id = v & od::kCobCanIdMask;
  const std::uint32_t reserved = ~(od::kCobInvalid | od::kCobBit30 | od::kCobCanIdMask);
  if ((v & od::kCobExtended) != 0 || (v & reserved) != 0) {
    return OdResult::kInvalidValue;
  }
  if (role == CobRole::kSync) {
    // Bit 31 is "don't care" for a SYNC consumer; bit 30 would make the board the producer.
    return (v & od::kCobBit30) != 0 || restricted_can_id(id) ? OdResult::kInvalidValue
                                                             : OdResult::kOk;
  }
  if (role == CobRole::kEmcy && (v & od::kCobBit30) != 0) {
    return OdResult::kInvalidValue;  // reserved for EMCY
  }
  const bool valid_now = (now & od::kCobInvalid) == 0;
  const bool valid_then = (v & od::kCobInvalid) == 0;
  if (valid_then && restricted_can_id(id)) {
    return OdResult::kInvalidValue;
  }
  if (role == CobRole::kTpdo && valid_then && (v & od::kCobBit30) == 0) {
    return OdResult::kInvalidValue;  // RTR allowed: the board answers no remote frame
  }
  if (valid_now && valid_then && id != (now & od::kCobCanIdMask)) {
    return OdResult::kInvalidValue;  // disable (bit 31) first, then move
  }
  return OdResult::kOk;
}

// The mapped object of an entry, or kCannotMap: an object of the dictionary marked mappable
// with the entry's length, or (RPDO) a dummy of a standard type.
inline OdResult check_mapped_object(const JointBoardDictionary& d, std::uint32_t map, bool rpdo) {
  const auto index = static_cast<std::uint16_t>(map >> 16U);
  const auto sub = static_cast<std::uint8_t>((map >> 8U) & 0xFFU);
  const std::uint32_t bits = map & 0xFFU;
  if (index >= 0x0002 && index <= 0x0007) {  // INTEGER8/16/32, UNSIGNED8/16/32 dummies
    constexpr std::array<std::uint32_t, 6> kDummyBits{8, 16, 32, 8, 16, 32};
    return rpdo && sub == 0 && bits == kDummyBits[index - 2U] ? OdResult::kOk
                                                              : OdResult::kCannotMap;
  }
  const protocol::OdEntry* e = d.find(index, sub);
  if (e == nullptr || (e->flags & protocol::od_flag::kPdoMappable) == 0 ||
      bits != 8U * protocol::od_size(e->type)) {
    return OdResult::kCannotMap;
  }
  // A received PDO writes its objects, a transmitted one reads them.
  const bool writable =
      e->access == protocol::OdAccess::kReadWrite || e->access == protocol::OdAccess::kWriteOnly;
  const bool readable = e->access != protocol::OdAccess::kWriteOnly;
  return (rpdo ? writable : readable) ? OdResult::kOk : OdResult::kCannotMap;
}

// The command slot (0..2) of a complete RPDO mapping in the board's layout, or -1.
inline int rpdo_layout_slot(const JointBoardDictionary& d) {
  int slot = -1;
  for (std::uint8_t k = 1; k < kRpdo1MappedObjects; ++k) {
    const std::uint32_t m = d.get(entry::rpdo1_map(k));
    if (m == od::mapping(od::kTargetTorque, 0, 16)) {
      if (slot >= 0) {
        return -1;
      }
      slot = k - 1;
    } else if (m != od::mapping(od::kDummyInt16, 0, 16)) {
      return -1;
    }
  }
  const bool controlword =
      d.get(entry::rpdo1_map(kRpdo1MappedObjects)) == od::mapping(od::kControlword, 0, 16);
  return controlword ? slot : -1;
}

inline bool tpdo_layout_ok(const JointBoardDictionary& d) {
  for (std::uint8_t k = 1; k <= kTpdo1MappedObjects; ++k) {
    if (d.get(entry::tpdo1_map(k)) != kTpdo1Map[k - 1U]) {
      return false;
    }
  }
  return true;
}

// A write of a PDO mapping record (`rpdo`: 0x1600, otherwise 0x1A00).
inline OdResult check_mapping(const JointBoardDictionary& d, const protocol::OdEntry& e,
                              std::int64_t v, bool rpdo) {
  const std::uint32_t cob = rpdo ? d.get(entry::kRpdo1CobId) : d.get(entry::kTpdo1CobId);
  if ((cob & od::kCobInvalid) == 0) {
    return OdResult::kUnsupportedAccess;  // the PDO is valid: disable it first
  }
  const std::uint8_t count =
      rpdo ? d.get(entry::kRpdo1MappedCount) : d.get(entry::kTpdo1MappedCount);
  if (e.sub != 0) {
    return count != 0 ? OdResult::kUnsupportedAccess
                      : check_mapped_object(d, static_cast<std::uint32_t>(v), rpdo);
  }
  const std::uint8_t want = rpdo ? kRpdo1MappedObjects : kTpdo1MappedObjects;
  if (v > want) {
    return OdResult::kValueTooHigh;  // the policy is asked before the entry's range
  }
  std::uint32_t bits = 0;
  for (std::int64_t n = 1; n <= v; ++n) {
    const auto k = static_cast<std::uint8_t>(n);
    const std::uint32_t m = rpdo ? d.get(entry::rpdo1_map(k)) : d.get(entry::tpdo1_map(k));
    if (check_mapped_object(d, m, rpdo) != OdResult::kOk) {
      return OdResult::kCannotMap;
    }
    bits += m & 0xFFU;
  }
  if (bits > 64) {
    return OdResult::kPdoTooLong;
  }
  if (v == 0) {
    return OdResult::kOk;  // no mapping: the PDO stays unused
  }
  const bool layout = v == want && (rpdo ? rpdo_layout_slot(d) >= 0 : tpdo_layout_ok(d));
  return layout ? OdResult::kOk : OdResult::kIncompatible;
}

// The watchdog periods 0x2120 that trip within an event timer of `ms` at `cycle_us`: the
// largest p with (p + 1) cycles <= ms; kValueTooLow if p < 1, kValueTooHigh if p > 255.
struct WatchdogFromTimer {
  OdResult result = OdResult::kOk;
  std::uint8_t periods = 0;
};
constexpr WatchdogFromTimer watchdog_from_event_timer(std::int64_t ms, std::uint32_t cycle_us) {
  const std::int64_t periods = ms * 1000 / (cycle_us == 0 ? 1 : cycle_us) - 1;
  if (periods < 1) {
    return {OdResult::kValueTooLow, 0};
  }
  if (periods > 255) {
    return {OdResult::kValueTooHigh, 0};
  }
  return {OdResult::kOk, static_cast<std::uint8_t>(periods)};
}

// The rules above for one write of `v` to `e`.
inline OdResult joint_board_may_write(const JointBoardDictionary& d, const JointRating& rating,
                                      const protocol::OdEntry& e, std::int64_t v,
                                      bool torque_enabled) {
  if (torque_enabled && e.index != od::kControlword) {
    return OdResult::kDeviceState;  // the controlword is a command: a master may disable
  }
  if (v < e.min || v > e.max) {
    return OdResult::kOk;  // out of the entry's range: the dictionary says so (0x0609003x)
  }
  const auto raw = static_cast<std::uint32_t>(v);
  switch (e.index) {
    case od::kPreDefinedErrors:
      return protocol::error_history_may_write(e, v);
    case od::kCobIdSync:
      return check_cob_id(CobRole::kSync, static_cast<std::uint32_t>(e.value), raw);
    case od::kCobIdEmcy:
      return check_cob_id(CobRole::kEmcy, static_cast<std::uint32_t>(e.value), raw);
    case od::kRpdo1Communication:
      if (e.sub == 1) {
        return check_cob_id(CobRole::kRpdo, static_cast<std::uint32_t>(e.value), raw);
      }
      if (e.sub == 2) {
        return v >= 241 && v <= 253 ? OdResult::kInvalidValue : OdResult::kOk;
      }
      if (e.sub == 5) {
        return watchdog_from_event_timer(v, d.get(entry::kCyclePeriod)).result;
      }
      return OdResult::kOk;
    case od::kTpdo1Communication:
      return e.sub == 1 ? check_cob_id(CobRole::kTpdo, static_cast<std::uint32_t>(e.value), raw)
                        : OdResult::kOk;
    case od::kRpdo1Mapping:
      return check_mapping(d, e, v, true);
    case od::kCommandSlot:  // it rewrites the RPDO mapping: the same rule as a mapping write
      return (d.get(entry::kRpdo1CobId) & od::kCobInvalid) != 0 ||
                     d.get(entry::kRpdo1MappedCount) == 0
                 ? OdResult::kOk
                 : OdResult::kUnsupportedAccess;
    case od::kCyclePeriod:  // the event timer stays, the watchdog periods follow
      return watchdog_from_event_timer(d.get(entry::kRpdo1EventTimer),
                                       static_cast<std::uint32_t>(v))
                         .result == OdResult::kOk
                 ? OdResult::kOk
                 : OdResult::kIncompatible;
    case od::kTpdo1Mapping:
      return check_mapping(d, e, v, false);
    default:
      return check_drive_limits(d, rating, e, v);
  }
}

// Objects that state one thing in two forms follow a client's write of either: the event
// timer 0x1400:05 (and a new cycle period 0x1006, which keeps it) sets the watchdog periods
// 0x2120 to the longest that trips within it; a write of 0x2120 sets the event timer,
// rounded up to whole ms (below a 1 ms cycle a read-back timer written again may lengthen
// the watchdog by the rounding); a complete RPDO mapping sets the command slot 0x2124, and
// a write of 0x2124 rewrites the mapping.
inline void follow_write(JointBoardDictionary& d, const protocol::OdEntry& e) {
  const std::uint32_t cycle_us = d.get(entry::kCyclePeriod);
  if (e.index == od::kRpdo1Communication && e.sub == 5) {
    d.set(entry::kWatchdogPeriods, watchdog_from_event_timer(e.value, cycle_us).periods);
  } else if (e.index == od::kCyclePeriod) {
    d.set(entry::kWatchdogPeriods,
          watchdog_from_event_timer(d.get(entry::kRpdo1EventTimer), cycle_us).periods);
  } else if (e.index == od::kWatchdogPeriods) {
    d.set(entry::kRpdo1EventTimer, rpdo_event_timer_ms(d.get(entry::kWatchdogPeriods), cycle_us));
  } else if (e.index == od::kRpdo1Mapping && e.sub == 0 && e.value == kRpdo1MappedObjects) {
    d.set(entry::kCommandSlot, static_cast<std::uint8_t>(rpdo_layout_slot(d)));
  } else if (e.index == od::kCommandSlot) {
    for (std::uint8_t k = 1; k <= kRpdo1MappedObjects; ++k) {
      d.set(entry::rpdo1_map(k), rpdo1_default_map(static_cast<std::uint8_t>(e.value), k));
    }
  }
  follow_limits(d, e);
}

// A set-up the dictionary's ranges cannot judge: the command PDO's COB-ID must be a valid
// one a client could have written, and the limits within the hardware rating.
inline bool joint_board_set_up_valid(const JointBoardDefaults& d) {
  return (d.rpdo_cob_id & od::kCobInvalid) == 0 &&
         check_cob_id(CobRole::kRpdo, od::kCobInvalid, d.rpdo_cob_id) == OdResult::kOk &&
         defaults_within_rating(d);
}

inline OdResult joint_board_may_read(const JointBoardDictionary& d, const protocol::OdEntry& e) {
  return protocol::error_history_may_read(e, d.get(entry::kErrorCount));
}

}  // namespace antsm::node
