// The pre-defined error field 0x1003 (CiA 301 7.5.2.5) of a device, kept in its object
// dictionary: sub 0 the number of errors, subs 1.. the errors, newest first. Writing 0 to
// sub 0 is the only write it takes (it clears the history); an entry beyond the number of
// errors has no data (0x08000024, as CANopenNode answers). One implementation for every
// device: the joint board's and the arm controller's access policies ask these rules.
#pragma once

#include "firmware/protocol/object_dictionary.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::protocol {

inline constexpr std::uint16_t kOdErrorHistory = 0x1003;

template <std::size_t N, std::size_t H>
void push_error(ObjectDictionary<N>& d, OdSlot<std::uint8_t> count,
                const std::array<OdSlot<std::uint32_t>, H>& entries, std::uint32_t error) {
  for (std::size_t k = H - 1; k > 0; --k) {
    d.publish(entries[k], d.get(entries[k - 1]));
  }
  d.publish(entries[0], error);
  const std::uint8_t n = d.get(count);
  d.publish(count, static_cast<std::uint8_t>(n < H ? n + 1 : H));
}

template <std::size_t N, std::size_t H>
void clear_errors(ObjectDictionary<N>& d, const std::array<OdSlot<std::uint32_t>, H>& entries) {
  for (const auto& e : entries) {
    d.publish(e, 0U);
  }
}

// The rules above for a client's read of `e` (`errors`: the present 0x1003:00) and write.
constexpr OdResult error_history_may_read(const OdEntry& e, std::uint8_t errors) {
  return e.index == kOdErrorHistory && e.sub > errors ? OdResult::kNoData : OdResult::kOk;
}
constexpr OdResult error_history_may_write(const OdEntry& e, std::int64_t v) {
  return e.index == kOdErrorHistory && v != 0 ? OdResult::kInvalidValue : OdResult::kOk;
}

}  // namespace antsm::protocol
