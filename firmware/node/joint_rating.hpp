// What a joint's hardware can take: the peak torque of its motor and output stage, and the
// travel of its mechanics. Built into the board's image with its set-up, never an object of
// the dictionary, so nothing written over the bus can raise it: the board's self-test
// refuses a set-up beyond it, and its access policy (joint_board_access.hpp) every write
// that would take the torque limit 0x6072 x 0x6076 above the peak or a software position
// limit 0x607D outside the travel (at the encoder resolution 0x608F then in force).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace antsm::node {

struct JointRating {
  std::uint32_t peak_torque_mnm = 300;  // Table 3.4, Phantom Omni joint 1: 0.30 N m
  // The mechanical travel, rad; +-inf where the mechanics have no stop the board must keep
  // to (the SIL's plants have their own hard stops).
  float travel_min_rad = -2.7F;
  float travel_max_rad = 2.7F;
};

// 0x6072 (per mille) x 0x6076 (mN m) within the peak: exact, in 64 bits.
constexpr bool torque_within_rating(const JointRating& r, std::uint32_t rated_mnm,
                                    std::uint32_t max_permille) {
  return std::uint64_t{rated_mnm} * max_permille <= std::uint64_t{r.peak_torque_mnm} * 1000U;
}

// Where a position of `counts` increments at the resolution 0x608F (`increments` per
// `revolutions`) lies: -1 below the travel, 0 within, +1 above; a limit within half an
// increment of the travel's end counts as within. In double precision: it runs at set-up and
// on an SDO write, never on the control path, and 2^31 increments need more than a float.
inline int travel_side(const JointRating& r, std::int32_t counts, std::uint32_t increments,
                       std::uint32_t revolutions) {
  if (increments == 0) {
    return 1;
  }
  const double rad_per_count =
      2.0 * std::numbers::pi * static_cast<double>(revolutions) / static_cast<double>(increments);
  const double half = 0.5 * rad_per_count;
  const double q = static_cast<double>(counts) * rad_per_count;
  if (q < static_cast<double>(r.travel_min_rad) - half) {
    return -1;
  }
  return q > static_cast<double>(r.travel_max_rad) + half ? 1 : 0;
}
inline bool position_within_travel(const JointRating& r, std::int32_t counts,
                                   std::uint32_t increments, std::uint32_t revolutions) {
  return travel_side(r, counts, increments, revolutions) == 0;
}

// A rating the board can work with: a peak above zero, a travel that is an interval.
inline bool rating_valid(const JointRating& r) {
  return r.peak_torque_mnm > 0 && !std::isnan(r.travel_min_rad) && !std::isnan(r.travel_max_rad) &&
         r.travel_min_rad < r.travel_max_rad;
}

}  // namespace antsm::node
