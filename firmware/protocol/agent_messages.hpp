// The bodies of the agent-link packets (agent_packet.hpp), one per message type, each naming
// its fields once in wire order (fields(self, visitor) serves encoder and decoder). Sizes in
// bytes; every number is float64 unless marked, matrices row by row.
//
//   type           body                                                         bytes
//   kState         AgentState: pose [p; xi] (7), rate (7), acceleration (7),      200
//                  energy index, Theta_hat, Phi, ||M^+||_1
//   kTeleopMaster  AgentState (200) and the master's joint angles q (3)           224
//   kTeleopSlave   Theta_hat_e (3 x 3, (6.5)-(6.6)), x_s, x_s_dot at its stamp,   177
//                  the stamp (int64 ns), valid (uint8); f_e (3); q (3)
//   kSmmsMotion    TaskMotion: pose (7), twist (6), twist rate (6)                152
//   kSmmsWrench    Theta_hat_0 (6 x 3, (7.5)-(7.6)), X_0 (6), x_0_dot (6),        249
//                  the stamp (int64 ns), valid (uint8)
//   kSmmsForward   the leader's TaskMotion (152), the follower's grasp target     353
//                  TaskMotion (152), its allocated wrench h_1 (6), target valid (uint8)
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/control/teleop/force_predictor.hpp"
#include "firmware/protocol/agent_packet.hpp"

#include <algorithm>
#include <cstddef>

namespace antsm::protocol {

namespace detail {

inline constexpr std::size_t kF64 = 8;  // bytes of one float64 field

template <typename S, typename V>
void state_fields(S& s, V& v) {
  v(s.pose);
  v(s.pose_rate);
  v(s.pose_accel);
  v(s.energy_index);
  v(s.theta_hat);
  v(s.regressor);
  v(s.inertia_pinv_norm);
}
inline constexpr std::size_t kStateBytes = 25 * kF64;

template <typename S, typename V>
void motion_fields(S& m, V& v) {
  v(m.pose);
  v(m.twist);
  v(m.accel);
}
inline constexpr std::size_t kMotionBytes = 19 * kF64;

template <typename S, typename V>
void environment_fields(S& e, V& v) {
  v(e.theta);
  v(e.position);
  v(e.velocity);
  v(e.sent);
  v(e.valid);
}
template <int K>
inline constexpr std::size_t kEnvironmentBytes = (3 * K + 2 * K) * 8 + 8 + 1;

}  // namespace detail

struct StateMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kState;
  static constexpr std::size_t kBodyBytes = detail::kStateBytes;
  control::AgentState state{};

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::state_fields(m.state, v);
  }
};

// The master's task-space state for the slave's sliding-mode laws and its joint angles for
// the P-like law of [88].
struct TeleopMasterMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kTeleopMaster;
  static constexpr std::size_t kBodyBytes = detail::kStateBytes + 3 * detail::kF64;
  control::AgentState state{};
  Vec3 q = Vec3::Zero();

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::state_fields(m.state, v);
    v(m.q);
  }
};

// The environment parameters (ours, (6.5)-(6.6)), the measured force (the NTSM baseline's
// direct transmission) and the joint angles (P-like).
struct TeleopSlaveMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kTeleopSlave;
  static constexpr std::size_t kBodyBytes = detail::kEnvironmentBytes<3> + 6 * detail::kF64;
  control::teleop::EnvironmentPacket<3> environment{};
  Vec3 f_e = Vec3::Zero();
  Vec3 q = Vec3::Zero();

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::environment_fields(m.environment, v);
    v(m.f_e);
    v(m.q);
  }
};

// Remark 7.2: the master's motion, the object's desired motion at the leader.
struct SmmsMotionMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kSmmsMotion;
  static constexpr std::size_t kBodyBytes = detail::kMotionBytes;
  control::smms::TaskMotion motion{};

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::motion_fields(m.motion, v);
  }
};

// The leader's wrench-estimator parameters for the master's prediction (7.7).
struct SmmsWrenchMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kSmmsWrench;
  static constexpr std::size_t kBodyBytes = detail::kEnvironmentBytes<6>;
  control::teleop::EnvironmentPacket<6> wrench{};

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::environment_fields(m.wrench, v);
  }
};

// The leader's own motion (the follower's a_10 neighbour), the follower's grasp target and its
// allocated wrench h_1 (world axes).
struct SmmsForwardMessage {
  static constexpr AgentMessageType kType = AgentMessageType::kSmmsForward;
  static constexpr std::size_t kBodyBytes = 2 * detail::kMotionBytes + 6 * detail::kF64 + 1;
  control::smms::TaskMotion leader{};
  control::smms::TaskMotion target{};
  Vec6 wrench = Vec6::Zero();
  bool target_valid = false;

  template <typename S, typename V>
  static void fields(S& m, V& v) {
    detail::motion_fields(m.leader, v);
    detail::motion_fields(m.target, v);
    v(m.wrench);
    v(m.target_valid);
  }
};

inline constexpr std::size_t kAgentPacketMaxBytes =
    std::max({kPacketBytes<StateMessage>, kPacketBytes<TeleopMasterMessage>,
              kPacketBytes<TeleopSlaveMessage>, kPacketBytes<SmmsMotionMessage>,
              kPacketBytes<SmmsWrenchMessage>, kPacketBytes<SmmsForwardMessage>});

}  // namespace antsm::protocol
