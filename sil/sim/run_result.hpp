// What a SIL run returns, whatever its kind: the run's timing, one entry per arm, one per
// network link, and the kind's own figures (detail: the consensus graph, Table 6.2 and
// Fig. 6.7 for a teleoperation run, §7.3's for an SMMS run).
#pragma once

#include "firmware/protocol/agent_inbox.hpp"
#include "sil/kinds/consensus/consensus_result.hpp"
#include "sil/kinds/smms/smms_result.hpp"
#include "sil/kinds/teleop/teleop_result.hpp"
#include "sil/net/channel.hpp"
#include "sil/net/silence_log.hpp"
#include "sil/report/metrics.hpp"
#include "sil/sim/node_bus.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace antsm::sil {

struct AgentResult {
  std::string name;
  std::string model;
  BoxStats error;              // the kind's tracking error norm over the metrics window, m
  BoxStats orientation_error;  // ||xi_i (x) xi_0* - (+-xi^I)|| (Lemma 3.2), same window
  BoxStats error_x;            // |x_i - x_0|, the x direction the thesis plots in §4.3.5
  double final_error = 0.0;
  // Phase shift (§4.1): the delay tau in [-1, 2] s minimising the RMS of p_i(t) - p_0(t - tau)
  // over the metrics window, on the record grid.
  double lag_s = 0.0;
  // Convergence time: the last time ||e|| exceeded convergence_fraction ||e(0)|| (0 if never).
  double convergence_s = 0.0;
  TransitionMetrics transition{};  // on the transition_axis coordinate, if one is set
  Vec3 max_abs_torque = Vec3::Zero();
  double saturated_fraction = 0.0;
  std::uint64_t rejected_steps = 0;
  bool diverged = false;
  // §4.3, when the controller estimates: the final noise estimates beside the truth, the
  // RMS velocity-estimation error and the energy index over the metrics window.
  bool estimated = false;
  Vec3 measurement_variance_true = Vec3::Zero();
  Vec3 measurement_variance_estimate = Vec3::Zero();
  Vec3 position_intensity_true = Vec3::Zero();
  Vec3 position_intensity_estimate = Vec3::Zero();
  double velocity_error_rms = 0.0;
  std::uint32_t covariance_repairs = 0;
  std::uint32_t covariance_resets = 0;
  BoxStats energy_index;
  double selected_fraction = 0.0;  // mean over the window of (sum Omega_j) / (neighbours)
  // The arm's CAN bus (node wiring): measured load, frames, the nodes' error counters and the
  // arm controller's latched fault.
  std::optional<NodeBusStats> bus;
};

struct LinkResult {
  std::string from;
  std::string to;
  double weight = 0.0;
  ChannelStats stats;
  std::uint64_t stale = 0;     // out-of-order arrivals ignored by the receiver
  std::uint64_t rejected = 0;  // packets the receiver's inbox refused
  std::array<std::uint64_t, protocol::kPacketErrorKinds> rejected_by{};  // by PacketError
  double max_age_s = 0.0;             // largest equivalent delay (3.34) seen by the controller
  std::vector<SilenceSpan> silences;  // the sender silent (timeout) and heard again
  bool silence_drop = false;          // the reaction: drop the term (true) or hold
};

// A link's figures: what its channel did and what the receiving inbox made of it.
template <typename Inbox>
LinkResult link_result(std::string from, std::string to, double weight, const ChannelStats& stats,
                       const Inbox& inbox, double max_age_s, const SilenceLog& silence) {
  LinkResult l;
  l.from = std::move(from);
  l.to = std::move(to);
  l.weight = weight;
  l.stats = stats;
  l.stale = inbox.counters().stale;
  l.rejected = inbox.counters().rejected;
  for (std::size_t k = 0; k < l.rejected_by.size(); ++k) {
    l.rejected_by[k] = inbox.counters().by_error[k];
  }
  l.max_age_s = max_age_s;
  l.silences = silence.spans();
  l.silence_drop = inbox.policy().silence == protocol::SilenceReaction::kDrop;
  return l;
}

using KindResult = std::variant<ConsensusResult, TeleopResult, SmmsResult>;

struct RunResult {
  double simulated_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t control_steps = 0;
  std::vector<AgentResult> agents;
  BoxStats pooled_error;  // the errors of all agents together ("agents.all")
  std::vector<LinkResult> links;
  KindResult detail;
};

// The run's kind-specific figures; throws std::logic_error if the run is of another kind.
template <typename R>
const R& result_of(const RunResult& r) {
  if (const R* d = std::get_if<R>(&r.detail)) {
    return *d;
  }
  throw std::logic_error("the run result holds no such kind of figures");
}

// Node wiring: called once per arm (by name) before its nodes boot; the function it returns
// (may be empty) sees every frame on that arm's bus, stamped with the nodes' clock.
using BusTapFactory = std::function<std::function<void(const hal::Frame&)>(const std::string&)>;

// The tap of one arm's bus; none when the factory is empty (nothing captures).
inline BusTap tap_of(const BusTapFactory& taps, const std::string& name) {
  return taps ? taps(name) : BusTap{};
}

}  // namespace antsm::sil
