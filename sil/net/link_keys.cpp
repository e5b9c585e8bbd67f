#include "sil/net/link_keys.hpp"

#include "firmware/protocol/blake2b.hpp"
#include "hal/sodium/sodium_mac.hpp"
#include "sil/report/atomic_file.hpp"

#include <sys/stat.h>

#include <toml++/toml.h>

#include <array>
#include <sstream>
#include <string_view>

namespace antsm::sil {

namespace keys_detail {
namespace {

constexpr std::string_view kFormat = "antsm-link-keys-1";

std::string where(const std::filesystem::path& path, const toml::node& n) {
  return path.string() + ":" + std::to_string(n.source().begin.line);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

std::uint8_t index_field(const toml::table& t, std::string_view key, const std::string& at,
                         std::size_t link) {
  const auto* v = t.get(key);
  const std::string name = "link[" + std::to_string(link) + "]." + std::string(key);
  if (v == nullptr) {
    throw KeyFileError(at + ": " + name + " is missing: expected an agent index 0-255");
  }
  const auto i = v->value<std::int64_t>();
  if (!v->is_integer() || !i || *i < 0 || *i > 255) {
    throw KeyFileError(at + ": " + name + " = " + (i ? std::to_string(*i) : "(not an integer)") +
                       ": expected an agent index 0-255");
  }
  return static_cast<std::uint8_t>(*i);
}

protocol::LinkKey key_field(const toml::table& t, const std::string& at, std::size_t link) {
  const std::string name = "link[" + std::to_string(link) + "].key";
  const auto s = t["key"].value<std::string>();
  if (!s) {
    throw KeyFileError(at + ": " + name + " is missing or not a string: expected " +
                       std::to_string(2 * protocol::kLinkKeyBytes) + " hex digits");
  }
  protocol::LinkKey k{};
  bool ok = s->size() == 2 * k.size();
  for (std::size_t i = 0; ok && i < k.size(); ++i) {
    const int hi = hex_digit((*s)[2 * i]);
    const int lo = hex_digit((*s)[2 * i + 1]);
    ok = hi >= 0 && lo >= 0;
    k[i] = static_cast<std::uint8_t>(ok ? (hi << 4) | lo : 0);
  }
  if (!ok) {  // the value itself is secret: only its length is named
    throw KeyFileError(at + ": " + name + " (" + std::to_string(s->size()) +
                       " characters, value not shown) is not a key: expected " +
                       std::to_string(2 * k.size()) + " hex digits");
  }
  return k;
}

void check_mode(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw KeyFileError(path.string() + ": cannot read the key file (does it exist?)");
  }
  if ((st.st_mode & 077U) != 0) {
    std::ostringstream mode;
    mode << std::oct << (st.st_mode & 0777U);
    throw KeyFileError(path.string() + ": key file mode is 0" + mode.str() +
                       ": refused, group or others may access it; expected 0600 (chmod 600 " +
                       path.string() + ")");
  }
}

}  // namespace
}  // namespace keys_detail

void Keyring::add(std::uint8_t from, std::uint8_t to, const protocol::LinkKey& key) {
  entries_.push_back(LinkKeyEntry{from, to, key});
}

const protocol::LinkKey* Keyring::find(std::uint8_t from, std::uint8_t to) const {
  for (const LinkKeyEntry& e : entries_) {
    if (e.from == from && e.to == to) {
      return &e.key;
    }
  }
  return nullptr;
}

// key = BLAKE2b-256("antsm-sil-link-key-1" || seed (8 bytes LE) || from || to), unkeyed.
Keyring derived_keyring(std::uint64_t seed, const std::vector<std::uint8_t>& agents) {
  Keyring r;
  constexpr std::string_view kLabel = "antsm-sil-link-key-1";
  for (const std::uint8_t from : agents) {
    for (const std::uint8_t to : agents) {
      if (from == to) {
        continue;
      }
      std::array<std::uint8_t, kLabel.size() + 10> msg{};
      std::copy(kLabel.begin(), kLabel.end(), msg.begin());
      for (std::size_t k = 0; k < 8; ++k) {
        msg[kLabel.size() + k] = static_cast<std::uint8_t>((seed >> (8U * k)) & 0xFFU);
      }
      msg[kLabel.size() + 8] = from;
      msg[kLabel.size() + 9] = to;
      protocol::LinkKey key{};
      protocol::blake2b({}, msg, key);
      r.add(from, to, key);
    }
  }
  return r;
}

Keyring random_keyring(const std::vector<std::uint8_t>& agents) {
  if (!hal::sodium::initialise()) {
    throw std::runtime_error("keygen: libsodium could not initialise (no entropy source?)");
  }
  Keyring r;
  for (const std::uint8_t from : agents) {
    for (const std::uint8_t to : agents) {
      if (from != to) {
        r.add(from, to, hal::sodium::random_key());
      }
    }
  }
  return r;
}

Keyring read_key_file(const std::filesystem::path& path) {
  keys_detail::check_mode(path);
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw KeyFileError(path.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                       std::string(e.description()));
  }
  const auto format = root["format"].value<std::string>();
  if (!format || *format != keys_detail::kFormat) {
    throw KeyFileError(path.string() + ": format = " + (format ? "\"" + *format + "\"" : "(none)") +
                       ": expected \"" + std::string(keys_detail::kFormat) + "\"");
  }
  for (const auto& [k, v] : root) {
    if (k.str() != "format" && k.str() != "link") {
      throw KeyFileError(keys_detail::where(path, v) + ": unknown key '" + std::string(k.str()) +
                         "': expected format or [[link]]");
    }
  }
  Keyring r;
  const toml::array* links = root["link"].as_array();
  if (links == nullptr || links->empty()) {
    throw KeyFileError(path.string() + ": no [[link]] tables: expected one per directed link");
  }
  for (std::size_t i = 0; i < links->size(); ++i) {
    const toml::table* t = (*links)[i].as_table();
    const std::string at = keys_detail::where(path, (*links)[i]);
    if (t == nullptr) {
      throw KeyFileError(at + ": link[" + std::to_string(i) + "] is not a table");
    }
    for (const auto& [k, v] : *t) {
      if (k.str() != "from" && k.str() != "to" && k.str() != "key") {
        throw KeyFileError(at + ": unknown key 'link[" + std::to_string(i) + "]." +
                           std::string(k.str()) + "': expected from, to, key");
      }
    }
    const std::uint8_t from = keys_detail::index_field(*t, "from", at, i);
    const std::uint8_t to = keys_detail::index_field(*t, "to", at, i);
    if (from == to) {
      throw KeyFileError(at + ": link[" + std::to_string(i) + "] from = to = " +
                         std::to_string(from) + ": expected two different agents");
    }
    if (r.find(from, to) != nullptr) {
      throw KeyFileError(at + ": link[" + std::to_string(i) + "] " + std::to_string(from) + " -> " +
                         std::to_string(to) + " appears twice: expected each once");
    }
    r.add(from, to, keys_detail::key_field(*t, at, i));
  }
  return r;
}

std::string key_file_text(const Keyring& keys) {
  std::ostringstream o;
  o << "# antsm agent link keys: one per directed link sender -> receiver. Secret: keep this\n"
       "# file mode 0600 and never commit it.\n"
    << "format = \"" << keys_detail::kFormat << "\"\n";
  constexpr std::string_view kHex = "0123456789abcdef";
  for (const LinkKeyEntry& e : keys.entries()) {
    o << "\n[[link]]\nfrom = " << int{e.from} << "\nto = " << int{e.to} << "\nkey = \"";
    for (const std::uint8_t b : e.key) {
      o << kHex[b >> 4U] << kHex[b & 0xFU];
    }
    o << "\"\n";
  }
  return o.str();
}

void write_key_file(const std::filesystem::path& path, const Keyring& keys) {
  AtomicFile f(path);
  std::filesystem::permissions(
      f.temporary(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  f.stream() << key_file_text(keys);
  f.commit();
}

}  // namespace antsm::sil
