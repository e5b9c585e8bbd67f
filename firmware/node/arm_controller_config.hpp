// How an arm controller is set up when it is built (ArmControllerConfig): its node-ID and
// its boards', the SYNC and heartbeat periods, the ratings it scales torques and angles by,
// and the CiA 302 part: what it expects of each board (0x1F84-0x1F88) and whether it writes
// the boards' PDO configuration at boot (arm_boot.hpp). From it come the controller's
// dictionary table (arm_controller_table_of) and each board's boot plan (boot_plans).
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/node/arm_boot.hpp"
#include "firmware/node/arm_controller_dictionary.hpp"
#include "firmware/node/arm_supervision.hpp"
#include "firmware/protocol/cob_id.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace antsm::node {

template <int N>
struct ArmControllerConfig {
  std::uint8_t node_id = 1;
  std::array<std::uint8_t, static_cast<std::size_t>(N)> joint_nodes{};
  TimeNs period = 1'000'000;         // SYNC period
  std::uint16_t heartbeat_ms = 100;  // own producer
  std::uint16_t joint_heartbeat_timeout_ms = 250;
  std::array<double, static_cast<std::size_t>(N)> rated_torque_nm{};  // 0x6076 of each board
  std::array<double, static_cast<std::size_t>(N)> counts_per_rev{};   // 0x608F of each board
  std::uint16_t max_torque_permille = 1000;                           // 0x6072 of the boards
  // CiA 302: each board's expected identity, checked before it is started.
  std::array<BoardIdentity, static_cast<std::size_t>(N)> board_identity{};
  // Written to each board at boot when configure_boards is set: the command RPDO (COB-ID
  // 0x200 + node_id, the board's slot = its joint, this transmission type), the SYNC
  // period, the command watchdog in SYNC periods, the feedback TPDO on every SYNC and the
  // board's heartbeat (below joint_heartbeat_timeout_ms).
  bool configure_boards = true;
  std::uint8_t board_rpdo_transmission = od::kTransmissionSynchronous;
  std::uint8_t board_watchdog_periods = 3;
  std::uint16_t board_heartbeat_ms = 100;
  // Command integrity (firmware/node/command_freshness.hpp): each board accepts a command
  // whose alive counter moved 1..board_alive_step (0x2127; 0 turns the counters off, the
  // feedback's too) and that arrives within the SYNC period of its SYNC (0x1007) when
  // board_command_window is set.
  std::uint8_t board_alive_step = 2;
  bool board_command_window = true;
  std::uint16_t sdo_timeout_ms = 50;  // a board's answer to each boot request
  std::uint32_t boot_time_ms = 5000;  // a board not heard by then is error B (0x1F89)
  // 0x1029:01, what the controller does on a communication error (a board's heartbeat lost
  // or its boot-up unexpected, its feedback PDO missing), after its quick stop: 1 stay
  // operational (the quick stop goes on reaching the healthy boards), 0 pre-operational
  // (no command PDO: each board's own watchdog reacts; SYNC, heartbeat, SDO go on), 2
  // stopped (heartbeat only). reset() makes it operational again.
  std::uint8_t communication_error = od::kErrorNoStateChange;
  // The plausibility, encoder and bus checks (arm_supervision.hpp).
  ArmSupervisionConfig<N> supervision{};
};

struct ArmControllerCounters {
  std::uint32_t syncs = 0;
  std::uint32_t control_steps = 0;
  std::uint32_t overruns = 0;
  std::uint32_t stale_steps = 0;
  std::uint32_t rejected_frames = 0;  // feedback with a wrong DLC or a repeated alive counter
  std::uint32_t tx_failures = 0;
};

// Each joint's torque limit 0x6072 x 0x6076 (N m) and increment (rad), for the supervision.
template <int N>
std::array<double, static_cast<std::size_t>(N)> torque_limits_nm(const ArmControllerConfig<N>& c) {
  std::array<double, static_cast<std::size_t>(N)> l{};
  for (std::size_t k = 0; k < l.size(); ++k) {
    l[k] = c.rated_torque_nm[k] * c.max_torque_permille * 1e-3;
  }
  return l;
}
template <int N>
std::array<double, static_cast<std::size_t>(N)> increments_rad(const ArmControllerConfig<N>& c) {
  std::array<double, static_cast<std::size_t>(N)> r{};
  for (std::size_t k = 0; k < r.size(); ++k) {
    r[k] = c.counts_per_rev[k] > 0.0 ? 2.0 * std::numbers::pi / c.counts_per_rev[k] : 0.0;
  }
  return r;
}

template <int N>
ArmControllerTable arm_controller_table_of(const ArmControllerConfig<N>& c) {
  ArmControllerTable t;
  t.period_us = static_cast<std::uint32_t>(c.period / 1000);
  t.heartbeat_ms = c.heartbeat_ms;
  t.joint_heartbeat_timeout_ms = c.joint_heartbeat_timeout_ms;
  t.joints = static_cast<std::uint8_t>(N);
  t.configure_boards = c.configure_boards;
  t.communication_error = c.communication_error;
  t.boot_time_ms = c.boot_time_ms;
  for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
    t.joint_nodes[k] = c.joint_nodes[k];
    t.identity[k] = c.board_identity[k];
  }
  return t;
}

template <int N>
std::array<BoardBootPlan, static_cast<std::size_t>(N)> boot_plans(const ArmControllerConfig<N>& c) {
  std::array<BoardBootPlan, static_cast<std::size_t>(N)> plans{};
  for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
    BoardBootPlan& p = plans[k];
    p.node = c.joint_nodes[k];
    p.identity = c.board_identity[k];
    p.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(c.rated_torque_nm[k] * 1e3));
    p.encoder_increments = static_cast<std::uint32_t>(std::lround(c.counts_per_rev[k]));
    p.configure = c.configure_boards;
    p.slot = static_cast<std::uint8_t>(k);
    p.command_cob_id = protocol::kCobRpdo1 + c.node_id;
    p.rpdo_transmission = c.board_rpdo_transmission;
    p.period_us = static_cast<std::uint32_t>(c.period / 1000);
    p.heartbeat_ms = c.board_heartbeat_ms;
    p.watchdog_periods = c.board_watchdog_periods;
    p.alive_step = c.board_alive_step;
    p.sync_window_us = c.board_command_window ? p.period_us : 0;
  }
  return plans;
}

}  // namespace antsm::node
