// A scenario file as a TOML document, and the --set overrides applied to it before it is
// read (toml_reader.hpp): dotted.key=value, the value in TOML syntax.
#include "sil/scenario/toml_reader.hpp"

#include "sil/common/data_file.hpp"

#include <cmath>
#include <sstream>
#include <string_view>

namespace antsm::sil {

toml::table parse_toml(std::string_view text, const std::string& name) {
  if (text.size() > kMaxScenarioFileBytes) {
    throw ScenarioError(name + ": " + std::to_string(text.size()) +
                        " B of TOML; expected at most " + byte_size_text(kMaxScenarioFileBytes) +
                        " (" + std::to_string(kMaxScenarioFileBytes) + " B)");
  }
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ScenarioError(name + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                        ": " + std::string(e.description()));
  }
}

toml::table load_toml(const std::string& path) {
  std::string text;
  try {
    text = read_data_file(path, kMaxScenarioFileBytes);
  } catch (const DataFileError& e) {
    throw ScenarioError(std::string(e.what()) + " (a scenario or sweep file)");
  }
  return parse_toml(text, path);
}

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set " + assignment +
                        ": expected key=value, e.g. network.delay.mean_s=0.1");
  }
  const auto trim = [](const std::string& v) {
    const auto b = v.find_first_not_of(" \t");
    const auto e = v.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
  };
  const std::string key = trim(assignment.substr(0, eq));
  const std::string text = trim(assignment.substr(eq + 1));
  if (key.size() > kMaxOverrideKeyChars) {
    throw ScenarioError("--set " + key.substr(0, 60) + "...: the key is " +
                        std::to_string(key.size()) + " characters long; expected at most " +
                        std::to_string(kMaxOverrideKeyChars));
  }
  if (text.size() > kMaxOverrideValueChars) {
    throw ScenarioError("--set " + key + ": the value is " + std::to_string(text.size()) +
                        " characters long; expected at most " +
                        std::to_string(kMaxOverrideValueChars));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", text);  // not a TOML value: take it as a string
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    parts.push_back(p);
  }
  toml::node* cur = &root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    const std::string& p = parts[i];
    if (auto* t = cur->as_table()) {
      if (last) {
        t->insert_or_assign(p, *parsed.get("v"));
        return;
      }
      if (t->get(p) == nullptr) {
        t->insert(p, toml::table{});
      }
      cur = t->get(p);
    } else if (auto* a = cur->as_array()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (end == p.c_str() || *end != '\0' || idx < 0 ||
          static_cast<std::size_t>(idx) >= a->size()) {
        throw ScenarioError("--set " + key + ": '" + p + "' is not an index of an array of " +
                            std::to_string(a->size()) + " (indices start at 0)");
      }
      if (last) {
        a->replace(a->cbegin() + idx, *parsed.get("v"));
        return;
      }
      cur = a->get(static_cast<std::size_t>(idx));
    } else {
      throw ScenarioError("--set " + key + ": '" + parts[i - 1] + "' is a value, not a table");
    }
  }
}

}  // namespace antsm::sil
