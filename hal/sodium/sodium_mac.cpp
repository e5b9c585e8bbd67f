#include "hal/sodium/sodium_mac.hpp"

#include <sodium.h>

namespace antsm::hal::sodium {

static_assert(protocol::kAgentTagBytes >= crypto_generichash_BYTES_MIN);
static_assert(protocol::kLinkKeyBytes >= crypto_generichash_KEYBYTES_MIN &&
              protocol::kLinkKeyBytes <= crypto_generichash_KEYBYTES_MAX);

bool initialise() {
  return sodium_init() >= 0;  // 1: already initialised
}

void mac(const protocol::LinkKey& key, std::span<const std::uint8_t> bytes,
         protocol::AgentTag& tag) {
  crypto_generichash(tag.data(), tag.size(), bytes.data(), bytes.size(), key.data(), key.size());
}

bool tags_equal(const protocol::AgentTag& a, const protocol::AgentTag& b) {
  return sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

protocol::LinkKey random_key() {
  protocol::LinkKey k{};
  randombytes_buf(k.data(), k.size());
  return k;
}

}  // namespace antsm::hal::sodium
