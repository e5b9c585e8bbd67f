// The lockstep loop of the engine (simulation.hpp): control period k at t_k = k T, with the
// packet periods (every network.packet_period_s), the recorded rows (every
// output.record_period_s) and the metrics window marked; after each period but the last the
// plants advance over [t_k, t_k + T].
// progress(fraction) is called about 20 times a second of wall time; the run's timing goes
// into the result.
#pragma once

#include "sil/common/time.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/period_tick.hpp"
#include "sil/sim/run_result.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>

namespace antsm::sil {

// control(tick) runs period k; advance(tick) moves the plants over [t_k, t_k + T].
template <typename Control, typename Advance>
void run_periods(const Scenario& sc, const std::function<void(double)>& progress, RunResult& result,
                 Control&& control, Advance&& advance) {
  const auto period_ns = to_ns(sc.control_period_s);
  const auto steps = static_cast<std::uint64_t>(std::llround(sc.duration_s / sc.control_period_s));
  const auto packet_every =
      static_cast<std::uint64_t>(std::llround(sc.network.packet_period_s / sc.control_period_s));
  const auto record_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(sc.record_period_s / sc.control_period_s)));
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_report = wall0;
  for (std::uint64_t k = 0;; ++k) {
    PeriodTick tick;
    tick.k = k;
    tick.now = static_cast<TimeNs>(k) * period_ns;
    tick.t_s = to_seconds(tick.now);
    tick.send = k % packet_every == 0;
    tick.record = k % record_every == 0;
    tick.in_window = tick.t_s >= sc.metrics_from_s - 1e-12 && tick.t_s <= sc.metrics_to_s + 1e-12;
    control(tick);
    if (k == steps) {
      break;
    }
    advance(tick);
    if (progress && (k & 0xFFU) == 0) {
      const auto wall = std::chrono::steady_clock::now();
      if (wall - last_report > std::chrono::milliseconds(50)) {
        last_report = wall;
        progress(static_cast<double>(k) / static_cast<double>(steps));
      }
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.control_steps = steps + 1;
  result.simulated_s = sc.duration_s;
}

}  // namespace antsm::sil
