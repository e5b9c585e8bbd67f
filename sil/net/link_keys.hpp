// Per-link keys of the authenticated agent link (firmware/protocol/agent_mac.hpp): one 32-byte
// key per directed link sender -> receiver, by agent index. A run's keys come from a key file
// (written by `antsm keygen`) or, without one, are derived from the scenario's seed so that a
// run stays reproducible bit for bit (derived keys protect nothing: anyone with the scenario
// has them; they exist so that the SIL carries the same authenticated bytes as a real link).
//
// Key file (TOML, mode 0600; refused when group or others may read or write it):
//   # antsm agent link keys
//   format = "antsm-link-keys-1"
//   [[link]]
//   from = 1            # sender agent index, 0-255
//   to = 2              # receiver agent index, 0-255, not from
//   key = "<64 hex digits>"
// Each directed pair at most once. Keys are never printed: errors name the file, the link and
// the field, never the key's digits.
#pragma once

#include "firmware/protocol/agent_mac.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::sil {

class KeyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinkKeyEntry {
  std::uint8_t from = 0;
  std::uint8_t to = 0;
  protocol::LinkKey key{};
};

class Keyring {
 public:
  void add(std::uint8_t from, std::uint8_t to, const protocol::LinkKey& key);
  const protocol::LinkKey* find(std::uint8_t from, std::uint8_t to) const;
  const std::vector<LinkKeyEntry>& entries() const { return entries_; }

 private:
  std::vector<LinkKeyEntry> entries_;
};

// Every directed pair of distinct agents in agents.
Keyring derived_keyring(std::uint64_t seed, const std::vector<std::uint8_t>& agents);
Keyring random_keyring(const std::vector<std::uint8_t>& agents);  // libsodium's randombytes

// Throws KeyFileError naming the file, the line, the field, the value and what was expected.
Keyring read_key_file(const std::filesystem::path& path);
// Atomic (a temporary file in the same folder, mode 0600 before any key is written, then a
// rename); throws std::runtime_error naming the file.
void write_key_file(const std::filesystem::path& path, const Keyring& keys);
// The text of a key file (tests).
std::string key_file_text(const Keyring& keys);

}  // namespace antsm::sil
