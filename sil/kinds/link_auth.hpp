// The authenticated agent link of one SIL run (sil/net/README.md "Authenticated link"): the
// run's keys (the scenario's [network.auth] key_file, else derived from its seed), the host
// MAC (libsodium, hal/sodium), and per directed link the sender's OutLink and the receiver's
// InboxPolicy (freshness from the link's delay bound, silence, plausibility). Every run kind
// wires its inboxes and outboxes through one of these; keys never leave it.
#pragma once

#include "firmware/protocol/agent_inbox.hpp"
#include "sil/net/delay_model.hpp"
#include "sil/net/link_keys.hpp"
#include "sil/scenario/scenario.hpp"

#include <cstdint>
#include <vector>

namespace antsm::sil {

class RunAuth {
 public:
  // agents: the run's agent indices (the packets' sender and receiver fields). Throws
  // ScenarioError when the key file cannot be read or lacks a link the run needs.
  RunAuth(const Scenario& sc, const std::vector<std::uint8_t>& agents);

  protocol::OutLink out(std::uint8_t from, std::uint8_t to) const;
  // delay: the link's delay model (the freshness bound's default comes from its maximum).
  protocol::InboxPolicy inbox(std::uint8_t from, std::uint8_t to, const DelaySpec& delay) const;
  double silence_timeout_s() const { return spec_.silence_timeout_s; }

 private:
  protocol::LinkAuth auth(std::uint8_t from, std::uint8_t to) const;

  AuthSpec spec_;
  double period_s_ = 1e-3;
  Keyring keys_;
};

}  // namespace antsm::sil
