// The agent link's message authentication code: a 16-byte keyed BLAKE2b (RFC 7693) tag over
// every byte of a packet before it, with a 32-byte key per directed link (sender -> receiver).
// The primitive is injected as a plain function (MacFunction) chosen once at composition
// time: portable_mac (blake2b.hpp, this folder) on the Cortex-M images, libsodium's
// crypto_generichash on Linux hosts (hal/sodium/sodium_mac.hpp). Both compute the same
// standard function; tests/unit/test_agent_mac.cpp checks they agree bit for bit. On hosts
// one indirect call per packet (not per sample) keeps every role's type independent of the
// host library; on the Cortex-M images the call is direct (compute_tag).
#pragma once

#include "firmware/protocol/blake2b.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace antsm::protocol {

inline constexpr std::size_t kLinkKeyBytes = 32;
inline constexpr std::size_t kAgentTagBytes = 16;
using LinkKey = std::array<std::uint8_t, kLinkKeyBytes>;
using AgentTag = std::array<std::uint8_t, kAgentTagBytes>;

// tag = BLAKE2b-128(key, bytes).
using MacFunction = void (*)(const LinkKey& key, std::span<const std::uint8_t> bytes,
                             AgentTag& tag);

inline void portable_mac(const LinkKey& key, std::span<const std::uint8_t> bytes, AgentTag& tag) {
  blake2b(key, bytes, tag);
}

// The tag with auth's primitive. On M-profile Arm cores (the images) the portable BLAKE2b is
// the only one and is called directly: the images keep a call graph without indirect calls,
// which their static stack bound needs (toolchain/checks/check_stack.py).
inline void compute_tag(const LinkKey& key, MacFunction mac, std::span<const std::uint8_t> bytes,
                        AgentTag& tag) {
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
  (void)mac;
  portable_mac(key, bytes, tag);
#else
  mac(key, bytes, tag);
#endif
}

// Constant-time comparison: the time taken never depends on where two tags differ.
inline bool tags_equal(std::span<const std::uint8_t, kAgentTagBytes> a,
                       std::span<const std::uint8_t, kAgentTagBytes> b) {
  std::uint8_t d = 0;
  for (std::size_t k = 0; k < kAgentTagBytes; ++k) {
    d = static_cast<std::uint8_t>(d | (a[k] ^ b[k]));
  }
  return d == 0;
}

// The key of one directed link and the primitive that uses it. Without a key a link accepts
// nothing (PacketError::kNoKey): there is no unauthenticated mode.
struct LinkAuth {
  LinkKey key{};
  MacFunction mac = &portable_mac;
  bool keyed = false;
};

}  // namespace antsm::protocol
