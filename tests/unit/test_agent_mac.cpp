// The firmware's portable BLAKE2b (firmware/protocol/blake2b.hpp) against RFC 7693's vector
// and against libsodium's crypto_generichash, the host backend (hal/sodium): the Cortex-M
// images and the SIL must compute the same tags bit for bit.
#include "firmware/protocol/agent_mac.hpp"
#include "firmware/protocol/blake2b.hpp"
#include "hal/sodium/sodium_mac.hpp"

#include <gtest/gtest.h>

#include <sodium.h>
#include <algorithm>

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace antsm::protocol {
namespace mac_test {
namespace test_agent_mac_local {

TEST(Blake2b, MatchesTheRfc7693AppendixAVector) {
  // BLAKE2b-512("abc"), RFC 7693 Appendix A.
  constexpr std::array<std::uint8_t, 64> kExpected = {
      0xBA, 0x80, 0xA5, 0x3F, 0x98, 0x1C, 0x4D, 0x0D, 0x6A, 0x27, 0x97, 0xB6, 0x9F,
      0x12, 0xF6, 0xE9, 0x4C, 0x21, 0x2F, 0x14, 0x68, 0x5A, 0xC4, 0xB7, 0x4B, 0x12,
      0xBB, 0x6F, 0xDB, 0xFF, 0xA2, 0xD1, 0x7D, 0x87, 0xC5, 0x39, 0x2A, 0xAB, 0x79,
      0x2D, 0xC2, 0x52, 0xD5, 0xDE, 0x45, 0x33, 0xCC, 0x95, 0x18, 0xD3, 0x8A, 0xA8,
      0xDB, 0xF1, 0x92, 0x5A, 0xB9, 0x23, 0x86, 0xED, 0xD4, 0x00, 0x99, 0x23};
  const std::array<std::uint8_t, 3> abc = {'a', 'b', 'c'};
  std::array<std::uint8_t, 64> out{};
  blake2b({}, abc, out);
  EXPECT_EQ(out, kExpected);
}

// Random keys of 16-64 bytes, messages of 0-600 bytes (every block boundary up to four
// blocks and past), outputs of 16-64 bytes; and the agent link's own 32-byte keys and 16-byte
// tags through both MacFunctions.
TEST(Blake2b, EqualsLibsodiumOverRandomKeysMessagesAndLengths) {
  ASSERT_TRUE(hal::sodium::initialise());
  std::mt19937_64 rng(20261222);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t key_bytes = 16 + static_cast<std::size_t>(trial % 49);
    const std::size_t msg_bytes = static_cast<std::size_t>(trial % 601);
    const std::size_t out_bytes = 16 + static_cast<std::size_t>((trial / 7) % 49);
    std::vector<std::uint8_t> key(key_bytes);
    std::vector<std::uint8_t> msg(msg_bytes);
    for (auto& b : key) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    for (auto& b : msg) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    std::vector<std::uint8_t> ours(out_bytes);
    std::vector<std::uint8_t> theirs(out_bytes);
    blake2b(key, msg, ours);
    crypto_generichash(theirs.data(), theirs.size(), msg.data(), msg.size(), key.data(),
                       key.size());
    ASSERT_EQ(ours, theirs) << "key " << key_bytes << " B, message " << msg_bytes << " B, out "
                            << out_bytes << " B";

    LinkKey link_key{};
    std::copy_n(key.begin(), std::min(key.size(), link_key.size()), link_key.begin());
    AgentTag a{};
    AgentTag b{};
    portable_mac(link_key, msg, a);
    hal::sodium::mac(link_key, msg, b);
    ASSERT_EQ(a, b);
    ASSERT_TRUE(tags_equal(a, b));
    ASSERT_TRUE(hal::sodium::tags_equal(a, b));
  }
}

TEST(AgentMac, TagsDifferForEveryFlippedBitAndComparisonSeesIt) {
  LinkKey key{};
  key.fill(7);
  std::array<std::uint8_t, 40> msg{};
  AgentTag base{};
  portable_mac(key, msg, base);
  for (std::size_t bit = 0; bit < msg.size() * 8; ++bit) {
    auto m = msg;
    m[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    AgentTag t{};
    portable_mac(key, m, t);
    ASSERT_FALSE(tags_equal(base, t)) << bit;
  }
}

TEST(AgentMac, RandomKeysAreNotRepeated) {
  ASSERT_TRUE(hal::sodium::initialise());
  EXPECT_NE(hal::sodium::random_key(), hal::sodium::random_key());
}

}  // namespace test_agent_mac_local
}  // namespace mac_test
}  // namespace antsm::protocol
