// The agent link's MAC on Linux hosts: libsodium's crypto_generichash (keyed BLAKE2b, RFC
// 7693) with a 16-byte tag, the same function as the firmware's portable one
// (firmware/protocol/agent_mac.hpp), and libsodium's randombytes_buf for new keys. Host code
// only; the SIL, the UDP processes and `antsm keygen` use it.
#pragma once

#include "firmware/protocol/agent_mac.hpp"

#include <cstdint>
#include <span>

namespace antsm::hal::sodium {

// sodium_init() once; false if libsodium cannot initialise (no entropy source).
[[nodiscard]] bool initialise();

// A protocol::MacFunction.
void mac(const protocol::LinkKey& key, std::span<const std::uint8_t> bytes,
         protocol::AgentTag& tag);

// Constant-time tag comparison (sodium_memcmp).
bool tags_equal(const protocol::AgentTag& a, const protocol::AgentTag& b);

// A new key from the operating system's random source. initialise() must have succeeded.
protocol::LinkKey random_key();

// The auth of one link with this backend.
inline protocol::LinkAuth link_auth(const protocol::LinkKey& key) {
  return protocol::LinkAuth{key, &mac, true};
}

}  // namespace antsm::hal::sodium
