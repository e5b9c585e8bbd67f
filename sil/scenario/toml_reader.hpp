// Strict reading of scenario TOML: every value is checked for type and range as it is read,
// and finish() rejects keys nobody read. Every error names the file, the line, the dotted
// key, the value found and what was expected, e.g.
//   sil/scenarios/x.toml:14: network.delay.mean_s = -0.1 is out of range: expected
//   0 <= mean_s <= 10 (s)
// Numbers may be written as TOML numbers or as constant expressions in strings ("pi/40").
#pragma once

#include "sil/scenario/expression.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  const char* unit = "";
};

class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, std::string file);

  bool has(std::string_view key) const;
  // Declares optional keys that were not read because they are absent, so the list of
  // allowed keys in an "unknown key" error is complete.
  void known(std::initializer_list<std::string_view> keys);

  double number(std::string_view key, Range r);
  double number_or(std::string_view key, double fallback, Range r);
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo,
                          std::int64_t hi);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  std::string choice(std::string_view key, std::initializer_list<std::string_view> options);
  std::string choice_or(std::string_view key, std::string fallback,
                        std::initializer_list<std::string_view> options);
  // A list of numbers; size 0 accepts any length.
  std::vector<std::string> strings_or(std::string_view key, std::vector<std::string> fallback);
  std::vector<double> numbers(std::string_view key, std::size_t size, Range r);
  std::vector<double> numbers_or(std::string_view key, std::vector<double> fallback,
                                 std::size_t size, Range r);
  std::vector<std::vector<double>> matrix(std::string_view key, Range r);
  // The elements of an array of scalars, unconverted.
  std::vector<const toml::node*> raw_array(std::string_view key);
  // A list of expressions of t (strings or numbers); size 0 accepts any length. derivatives:
  // how many time derivatives the run takes of each, built here once so that one beyond the
  // limits (expression.hpp) is an error naming the key.
  std::vector<Expression> expressions(std::string_view key, std::size_t size,
                                      const std::map<std::string, double>& constants,
                                      int derivatives = 0);
  // The numeric constants of a table (name = number or constant expression).
  std::map<std::string, double> constants();

  TableReader table(std::string_view key);
  std::optional<TableReader> optional_table(std::string_view key);
  std::vector<TableReader> tables(std::string_view key);  // array of tables

  // Rejects every key of this table that was not read.
  void finish() const;

  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  std::string path(std::string_view key) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* get(std::string_view key);
  const toml::node& require(std::string_view key);
  double to_number(std::string_view key, const toml::node& n, Range r,
                   const std::string& shown_key) const;
  std::string location(const toml::node* n) const;

  const toml::table* table_;
  std::string prefix_;
  std::string file_;
  std::set<std::string, std::less<>> used_;
};

// Loads and parses a TOML file (a regular file of at most kMaxScenarioFileBytes,
// sil/common/data_file.hpp); throws ScenarioError with the parser's line and column.
toml::table load_toml(const std::string& path);
// Parses TOML text (at most kMaxScenarioFileBytes) that errors call name.
toml::table parse_toml(std::string_view text, const std::string& name);

// --set: a key of at most kMaxOverrideKeyChars characters, a value of at most
// kMaxOverrideValueChars (room for three expressions of kMaxExpressionChars).
inline constexpr std::size_t kMaxOverrideKeyChars = 256;
inline constexpr std::size_t kMaxOverrideValueChars = 16384;

// Applies "dotted.key=value" (numeric path segments index arrays, value parsed as a TOML
// value or else taken as a string). Throws ScenarioError naming the key.
void apply_override(toml::table& root, const std::string& assignment);

}  // namespace antsm::sil
