// The protocol layer is header-only; this translation unit puts its templates for both
// precisions (double on the arm controller, float on the joint boards) into the firmware
// library, so every header is compiled with the firmware flags on host and target.
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "firmware/protocol/agent_packet.hpp"
#include "firmware/protocol/bus_load.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/heartbeat.hpp"
#include "firmware/protocol/joint_pdo.hpp"
#include "firmware/protocol/nmt.hpp"
#include "firmware/protocol/object_dictionary.hpp"
#include "firmware/protocol/od_entry.hpp"
#include "firmware/protocol/od_result.hpp"
#include "firmware/protocol/sdo_server.hpp"
#include "hal/agent_link.hpp"

namespace antsm::protocol {
template Scaled16 to_permille<float>(float, float);
template Scaled16 to_permille<double>(double, double);
template float from_permille<float>(std::int16_t, float);
template double from_permille<double>(std::int16_t, double);
template Scaled16 to_velocity_units<float>(float);
template Scaled16 to_velocity_units<double>(double);
template class HeartbeatConsumer<8>;
template class AgentInbox<StateMessage>;
template class AgentInbox<TeleopMasterMessage>;
template class AgentInbox<TeleopSlaveMessage>;
template class AgentInbox<SmmsMotionMessage>;
template class AgentInbox<SmmsWrenchMessage>;
template class AgentInbox<SmmsForwardMessage>;
static_assert(kAgentPacketMaxBytes <= hal::kMaxDatagramBytes, "a packet must fit one datagram");

// The budget of the default configuration is a compile-time fact (issue: <= 70 %).
static_assert(worst_case_frame_bits(8) == 135 && worst_case_frame_bits(0) == 55);
static_assert(bus_load(BusConfig{}).load <= 0.70, "3 joints at 1 kHz exceed 70 % of 1 Mbit/s");
}  // namespace antsm::protocol
