#include "sil/kinds/link_auth.hpp"

#include "hal/sodium/sodium_mac.hpp"
#include "sil/common/time.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <algorithm>
#include <string>

namespace antsm::sil {

RunAuth::RunAuth(const Scenario& sc, const std::vector<std::uint8_t>& agents)
    : spec_(sc.network.auth), period_s_(sc.control_period_s) {
  if (!hal::sodium::initialise()) {
    throw ScenarioError("network.auth: libsodium could not initialise");
  }
  if (spec_.key_file.empty()) {
    keys_ = derived_keyring(sc.seed, agents);
    return;
  }
  try {
    keys_ = read_key_file(spec_.key_file);
  } catch (const KeyFileError& e) {
    throw ScenarioError(std::string("network.auth.key_file: ") + e.what());
  }
  for (const std::uint8_t from : agents) {
    for (const std::uint8_t to : agents) {
      if (from != to && keys_.find(from, to) == nullptr) {
        throw ScenarioError("network.auth.key_file: " + spec_.key_file + " has no key for link " +
                            std::to_string(from) + " -> " + std::to_string(to) +
                            ": expected one per directed link of the run (antsm keygen)");
      }
    }
  }
}

protocol::LinkAuth RunAuth::auth(std::uint8_t from, std::uint8_t to) const {
  const protocol::LinkKey* k = keys_.find(from, to);
  return k != nullptr ? hal::sodium::link_auth(*k) : protocol::LinkAuth{};  // none: rejects all
}

protocol::OutLink RunAuth::out(std::uint8_t from, std::uint8_t to) const {
  return protocol::OutLink{to, auth(from, to)};
}

protocol::InboxPolicy RunAuth::inbox(std::uint8_t from, std::uint8_t to,
                                     const DelaySpec& delay) const {
  protocol::InboxPolicy p;
  p.auth = auth(from, to);
  p.receiver = to;
  p.session_start_ns = 0;  // every agent of a run starts at t = 0
  const double age_s = spec_.max_age_s >= 0.0
                           ? spec_.max_age_s
                           : delay.max_delay_s() + std::max(0.1, 10.0 * period_s_);
  p.max_age_ns = to_ns(age_s);
  p.max_lead_ns = to_ns(spec_.max_lead_s);
  p.silence_timeout_ns = to_ns(spec_.silence_timeout_s);
  p.silence =
      spec_.silence_drop ? protocol::SilenceReaction::kDrop : protocol::SilenceReaction::kHold;
  p.bounds.position_m = spec_.position_bound_m;
  p.bounds.velocity = spec_.velocity_bound;
  p.bounds.acceleration = spec_.acceleration_bound;
  p.bounds.force = spec_.force_bound;
  return p;
}

}  // namespace antsm::sil
