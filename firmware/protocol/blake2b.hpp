// BLAKE2b (RFC 7693), keyed, written from the RFC's text: the agent link's MAC on targets
// without libsodium (agent_mac.hpp). Output 1-64 bytes, key 0-64 bytes, no heap, no tables
// beyond the RFC's IV and permutation, no data-dependent branches or indexes (the key is
// secret). On Linux hosts the same MAC comes from libsodium's crypto_generichash
// (hal/sodium); a host test asserts bit-identical tags over random keys and messages and the
// RFC's Appendix A vector.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace antsm::protocol {

class Blake2b {
 public:
  static constexpr std::size_t kBlockBytes = 128;
  static constexpr std::size_t kMaxOutBytes = 64;
  static constexpr std::size_t kMaxKeyBytes = 64;

  // out_bytes in 1..64, key at most 64 bytes; out of range they are clamped (callers pass
  // compile-time constants, checked by their static_asserts).
  Blake2b(std::size_t out_bytes, std::span<const std::uint8_t> key)
      : h_(initial_state(clamped(out_bytes, 1, kMaxOutBytes),
                         clamped(key.size(), 0, kMaxKeyBytes))),
        out_bytes_(clamped(out_bytes, 1, kMaxOutBytes)) {
    const std::size_t key_bytes = clamped(key.size(), 0, kMaxKeyBytes);
    if (key_bytes > 0) {
      update(key.first(key_bytes));
      fill_ = kBlockBytes;  // the key block, zero padded, is a whole block of its own
    }
  }

  void update(std::span<const std::uint8_t> in) {
    std::size_t at = 0;
    while (at < in.size()) {
      if (fill_ == kBlockBytes) {  // compress a full block only once more input follows
        count_ += kBlockBytes;
        compress(false);
        fill_ = 0;
      }
      const std::size_t n =
          in.size() - at < kBlockBytes - fill_ ? in.size() - at : kBlockBytes - fill_;
      for (std::size_t k = 0; k < n; ++k) {
        block_[fill_ + k] = in[at + k];
      }
      fill_ += n;
      at += n;
    }
  }

  // Writes the first out.size() (at most the configured length) bytes of the digest.
  void final(std::span<std::uint8_t> out) {
    count_ += fill_;
    for (std::size_t k = fill_; k < kBlockBytes; ++k) {
      block_[k] = 0;
    }
    compress(true);
    for (std::size_t k = 0; k < out.size() && k < out_bytes_; ++k) {
      out[k] = static_cast<std::uint8_t>((h_[k / 8] >> (8U * (k % 8))) & 0xFFU);
    }
  }

 private:
  static constexpr std::array<std::uint64_t, 8> kIv = {
      0x6a09e667f3bcc908ULL, 0xbb67ae8584caa73bULL, 0x3c6ef372fe94f82bULL, 0xa54ff53a5f1d36f1ULL,
      0x510e527fade682d1ULL, 0x9b05688c2b3e6c1fULL, 0x1f83d9abfb41bd6bULL, 0x5be0cd19137e2179ULL};
  // Table 2 of the RFC; rounds 10 and 11 reuse rows 0 and 1.
  static constexpr std::array<std::array<std::uint8_t, 16>, 10> kSigma = {{
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {14, 10, 4, 8, 9, 15, 13, 6, 1, 12, 0, 2, 11, 7, 5, 3},
      {11, 8, 12, 0, 5, 2, 15, 13, 10, 14, 3, 6, 7, 1, 9, 4},
      {7, 9, 3, 1, 13, 12, 11, 14, 2, 6, 5, 10, 4, 0, 15, 8},
      {9, 0, 5, 7, 2, 4, 10, 15, 14, 1, 11, 12, 6, 8, 3, 13},
      {2, 12, 6, 10, 0, 11, 8, 3, 4, 13, 7, 5, 15, 14, 1, 9},
      {12, 5, 1, 15, 14, 13, 4, 10, 0, 7, 6, 3, 9, 2, 8, 11},
      {13, 11, 7, 14, 12, 1, 3, 9, 5, 0, 15, 4, 8, 6, 2, 10},
      {6, 15, 14, 9, 11, 3, 0, 8, 12, 2, 13, 7, 1, 4, 10, 5},
      {10, 2, 8, 4, 7, 6, 1, 5, 15, 11, 9, 14, 3, 12, 13, 0},
  }};

  static constexpr std::size_t clamped(std::size_t v, std::size_t lo, std::size_t hi) {
    return v < lo ? lo : (v > hi ? hi : v);
  }

  // The parameter block's first word (2.5): digest length, key length, fanout 1, depth 1.
  static constexpr std::array<std::uint64_t, 8> initial_state(std::size_t out_bytes,
                                                              std::size_t key_bytes) {
    std::array<std::uint64_t, 8> h = kIv;
    h[0] ^= 0x01010000U ^ (static_cast<std::uint64_t>(key_bytes) << 8U) ^ out_bytes;
    return h;
  }

  static constexpr std::uint64_t rotr(std::uint64_t x, unsigned n) {
    return (x >> n) | (x << (64U - n));
  }

  // The mixing function G (3.1).
  static constexpr void mix(std::array<std::uint64_t, 16>& v, std::size_t a, std::size_t b,
                            std::size_t c, std::size_t d, std::uint64_t x, std::uint64_t y) {
    v[a] = v[a] + v[b] + x;
    v[d] = rotr(v[d] ^ v[a], 32);
    v[c] = v[c] + v[d];
    v[b] = rotr(v[b] ^ v[c], 24);
    v[a] = v[a] + v[b] + y;
    v[d] = rotr(v[d] ^ v[a], 16);
    v[c] = v[c] + v[d];
    v[b] = rotr(v[b] ^ v[c], 63);
  }

  // The compression function F (3.2); the byte counter fits 64 bits here (packets are short).
  // The rounds stay a loop: unrolled, the image's code spills more on a 32-bit core (15 %
  // more instructions per packet measured under QEMU).
  void compress(bool last) {
    std::array<std::uint64_t, 16> m{};
    for (std::size_t i = 0; i < 16; ++i) {
      for (std::size_t k = 0; k < 8; ++k) {
        m[i] |= static_cast<std::uint64_t>(block_[8 * i + k]) << (8U * k);
      }
    }
    std::array<std::uint64_t, 16> v{};
    for (std::size_t i = 0; i < 8; ++i) {
      v[i] = h_[i];
      v[i + 8] = kIv[i];
    }
    v[12] ^= count_;  // the high word of the 128-bit counter stays 0
    if (last) {
      v[14] = ~v[14];
    }
    for (std::size_t r = 0; r < 12; ++r) {
      const auto& s = kSigma[r % 10];
      mix(v, 0, 4, 8, 12, m[s[0]], m[s[1]]);
      mix(v, 1, 5, 9, 13, m[s[2]], m[s[3]]);
      mix(v, 2, 6, 10, 14, m[s[4]], m[s[5]]);
      mix(v, 3, 7, 11, 15, m[s[6]], m[s[7]]);
      mix(v, 0, 5, 10, 15, m[s[8]], m[s[9]]);
      mix(v, 1, 6, 11, 12, m[s[10]], m[s[11]]);
      mix(v, 2, 7, 8, 13, m[s[12]], m[s[13]]);
      mix(v, 3, 4, 9, 14, m[s[14]], m[s[15]]);
    }
    for (std::size_t i = 0; i < 8; ++i) {
      h_[i] ^= v[i] ^ v[i + 8];
    }
  }

  std::array<std::uint64_t, 8> h_{};
  std::array<std::uint8_t, kBlockBytes> block_{};
  std::uint64_t count_ = 0;
  std::size_t fill_ = 0;
  std::size_t out_bytes_ = 0;
};

// One keyed digest of in into out (out.size() bytes, 1-64).
inline void blake2b(std::span<const std::uint8_t> key, std::span<const std::uint8_t> in,
                    std::span<std::uint8_t> out) {
  Blake2b b(out.size(), key);
  b.update(in);
  b.final(out);
}

}  // namespace antsm::protocol
