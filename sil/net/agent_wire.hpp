// What crosses the simulated inter-agent network: bytes, not structs. Every message an agent
// sends is an encoded packet of the firmware's agent-packet family
// (firmware/protocol/agent_packet.hpp, agent_messages.hpp) and is decoded on arrival by the
// receiver's firmware inbox (agent_inbox.hpp); a packet the inbox rejects is counted there and
// never reaches a control law. Every packet is signed for its directed link (the run's keys,
// sil/kinds/link_auth.hpp). Fixed size: a packet is at most kAgentPacketMaxBytes.
#pragma once

#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "sil/net/channel.hpp"

#include <array>
#include <cstdint>
#include <span>

namespace antsm::sil {

struct WireBytes {
  std::array<std::uint8_t, protocol::kAgentPacketMaxBytes> bytes{};
  std::uint16_t size = 0;
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

// One message of the sending agent for one link, numbered, stamped and signed by its outbox.
template <protocol::AgentMessage M>
WireBytes encode_for_wire(protocol::AgentOutbox& out, TimeNs now, const M& m,
                          const protocol::OutLink& link) {
  WireBytes w;
  w.size = static_cast<std::uint16_t>(out.encode(now, m, link, w.bytes));
  return w;
}

// The receiving end of a channel: each datagram arriving by now goes to the firmware inbox,
// which sees now as its clock.
template <protocol::AgentMessage M>
class InboxDelivery {
 public:
  InboxDelivery(protocol::AgentInbox<M>& inbox, TimeNs now) : inbox_(&inbox), now_(now) {}
  void accept(const Packet<WireBytes>& p) { inbox_->accept(p.payload.view(), now_); }

 private:
  protocol::AgentInbox<M>* inbox_;
  TimeNs now_;
};

}  // namespace antsm::sil
