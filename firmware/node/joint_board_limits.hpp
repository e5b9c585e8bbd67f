// The joint board's rules for writes of its limits against the hardware rating
// (joint_rating.hpp) and against each other, part of its access policy:
//  - 0x6072 max torque and 0x6076 motor rated torque: their product (the torque limit, mN m)
//    never above the rating's peak; the write that would take it there is too high
//    (0x06090031), whichever of the two it is;
//  - 0x607D software position limits: each within the rating's travel at the resolution
//    0x608F in force (0x06090032 below it, 0x06090031 above), and the minimum not above the
//    maximum (0x06040043; move a window by writing the limit on its side of travel first);
//  - 0x608F encoder resolution: refused (0x06040043) when the present limits 0x607D would
//    then name positions outside the travel.
// What follows an accepted write: 0x6071's range is +-0x6072 (follow_limits()), so a target
// 0x6072 lets through is always stored, and one beyond it is refused and counted.
#pragma once

#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/node/joint_rating.hpp"
#include "firmware/protocol/od_result.hpp"

#include <cstdint>

namespace antsm::node {

inline protocol::OdResult check_travel(const JointRating& r, std::int64_t counts,
                                       std::uint32_t increments, std::uint32_t revolutions) {
  const int side = travel_side(r, static_cast<std::int32_t>(counts), increments, revolutions);
  if (side == 0) {
    return protocol::OdResult::kOk;
  }
  return side < 0 ? protocol::OdResult::kValueTooLow : protocol::OdResult::kValueTooHigh;
}

// A write of `v` (within the entry's range) to `e`.
inline protocol::OdResult check_drive_limits(const JointBoardDictionary& d, const JointRating& r,
                                             const protocol::OdEntry& e, std::int64_t v) {
  using protocol::OdResult;
  const std::uint32_t increments = d.get(entry::kEncoderIncrements);
  const std::uint32_t revolutions = d.get(entry::kMotorRevolutions);
  switch (e.index) {
    case od::kMaxTorque:
      return torque_within_rating(r, d.get(entry::kRatedTorque), static_cast<std::uint32_t>(v))
                 ? OdResult::kOk
                 : OdResult::kValueTooHigh;
    case od::kRatedTorque:
      return torque_within_rating(r, static_cast<std::uint32_t>(v), d.get(entry::kMaxTorque))
                 ? OdResult::kOk
                 : OdResult::kValueTooHigh;
    case od::kSoftwareLimits: {
      if (e.sub != 1 && e.sub != 2) {
        return OdResult::kOk;
      }
      if (const OdResult t = check_travel(r, v, increments, revolutions); t != OdResult::kOk) {
        return t;
      }
      const bool crossed =
          e.sub == 1 ? v > d.get(entry::kPositionMax) : v < d.get(entry::kPositionMin);
      return crossed ? OdResult::kIncompatible : OdResult::kOk;
    }
    case od::kEncoderResolution: {
      if (e.sub != 1 && e.sub != 2) {
        return OdResult::kOk;
      }
      const auto n = static_cast<std::uint32_t>(v);
      const std::uint32_t inc = e.sub == 1 ? n : increments;
      const std::uint32_t rev = e.sub == 2 ? n : revolutions;
      const bool inside = position_within_travel(r, d.get(entry::kPositionMin), inc, rev) &&
                          position_within_travel(r, d.get(entry::kPositionMax), inc, rev);
      return inside ? OdResult::kOk : OdResult::kIncompatible;
    }
    default:
      return OdResult::kOk;
  }
}

// After an accepted write of `e`: the target torque's range follows the max torque.
inline void follow_limits(JointBoardDictionary& d, const protocol::OdEntry& e) {
  if (e.index == od::kMaxTorque) {
    const std::int64_t m = d.get(entry::kMaxTorque);
    d.set_range(od::kTargetTorque, 0, -m, m);
  }
}

// A set-up within its rating: the torque limit, both position limits, the limits in order.
inline bool defaults_within_rating(const JointBoardDefaults& v) {
  const JointRating& r = v.rating;
  return rating_valid(r) && torque_within_rating(r, v.rated_torque_mnm, v.max_torque_permille) &&
         v.position_min <= v.position_max &&
         position_within_travel(r, v.position_min, v.encoder_counts, 1) &&
         position_within_travel(r, v.position_max, v.encoder_counts, 1);
}

}  // namespace antsm::node
