#include "sil/report/matlab_names.hpp"

#include <algorithm>
#include <array>
#include <set>

namespace antsm::sil {

namespace {

// iskeyword() of MATLAB and of Octave 7.
constexpr auto kKeywords = std::to_array<std::string_view>({"__FILE__",
                                                            "__LINE__",
                                                            "break",
                                                            "case",
                                                            "catch",
                                                            "classdef",
                                                            "continue",
                                                            "do",
                                                            "else",
                                                            "elseif",
                                                            "end",
                                                            "end_try_catch",
                                                            "end_unwind_protect",
                                                            "endclassdef",
                                                            "endenumeration",
                                                            "endevents",
                                                            "endfor",
                                                            "endfunction",
                                                            "endif",
                                                            "endmethods",
                                                            "endparfor",
                                                            "endproperties",
                                                            "endspmd",
                                                            "endswitch",
                                                            "endwhile",
                                                            "enumeration",
                                                            "events",
                                                            "for",
                                                            "function",
                                                            "global",
                                                            "if",
                                                            "methods",
                                                            "otherwise",
                                                            "parfor",
                                                            "persistent",
                                                            "properties",
                                                            "return",
                                                            "spmd",
                                                            "switch",
                                                            "try",
                                                            "until",
                                                            "unwind_protect",
                                                            "unwind_protect_cleanup",
                                                            "while"});

bool is_letter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}
bool is_identifier_char(char c) {
  return is_letter(c) || (c >= '0' && c <= '9') || c == '_';
}

struct CodePoint {
  std::uint32_t value;
  std::size_t length;  // bytes
};

// The code point of the UTF-8 sequence at s[i]; U+FFFD of one byte for an invalid, truncated,
// overlong or surrogate sequence.
CodePoint decode_utf8(std::string_view s, std::size_t i) {
  constexpr CodePoint kInvalid{0xFFFD, 1};
  const auto b = static_cast<unsigned char>(s[i]);
  const std::size_t n = b < 0x80           ? 1
                        : (b >> 5) == 0x6  ? 2
                        : (b >> 4) == 0xE  ? 3
                        : (b >> 3) == 0x1E ? 4
                                           : 0;
  if (n == 0 || i + n > s.size()) {
    return kInvalid;
  }
  std::uint32_t cp = n == 1 ? b : b & (0x7FU >> n);
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(s[i + k]);
    if ((c >> 6) != 0x2) {
      return kInvalid;
    }
    cp = (cp << 6) | (c & 0x3FU);
  }
  const std::uint32_t least = n == 2 ? 0x80 : n == 3 ? 0x800 : n == 4 ? 0x10000 : 0;
  if (cp < least || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    return kInvalid;
  }
  return {cp, n};
}

}  // namespace

std::string matlab_identifier(std::string_view name) {
  std::string id(name);
  std::ranges::replace_if(
      id, [](char c) { return !is_identifier_char(c); }, '_');
  if (id.empty() || !is_letter(id.front()) || std::ranges::find(kKeywords, id) != kKeywords.end()) {
    id.insert(0, "x");
  }
  if (id.size() > kMatlabNameMax) {
    id.resize(kMatlabNameMax);
  }
  return id;
}

std::vector<std::string> matlab_field_names(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  out.reserve(names.size());
  std::set<std::string> taken;
  for (const std::string& n : names) {
    const std::string id = matlab_identifier(n);
    std::string candidate = id;
    for (int k = 2; taken.contains(candidate); ++k) {
      const std::string suffix = "_" + std::to_string(k);
      candidate = id.substr(0, std::min(id.size(), kMatlabNameMax - suffix.size())) + suffix;
    }
    taken.insert(candidate);
    out.push_back(std::move(candidate));
  }
  return out;
}

std::vector<std::uint16_t> utf16_units(std::string_view utf8) {
  std::vector<std::uint16_t> out;
  out.reserve(utf8.size());
  for (std::size_t i = 0; i < utf8.size();) {
    const auto [cp, length] = decode_utf8(utf8, i);
    if (cp >= 0x10000) {
      out.push_back(static_cast<std::uint16_t>(0xD800 + ((cp - 0x10000) >> 10)));
      out.push_back(static_cast<std::uint16_t>(0xDC00 + ((cp - 0x10000) & 0x3FF)));
    } else {
      out.push_back(static_cast<std::uint16_t>(cp));
    }
    i += length;
  }
  return out;
}

}  // namespace antsm::sil
