#include "sil/scenario/toml_reader.hpp"

#include <cmath>
#include <sstream>

namespace antsm::sil {

namespace {

std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string show_node(const toml::node& n) {
  std::ostringstream s;
  if (const auto* str = n.as_string()) {
    s << '"' << str->get() << '"';
  } else {
    n.visit([&s](const auto& v) { s << v; });
  }
  std::string out = s.str();
  if (out.size() > 60) {
    out = out.substr(0, 57) + "...";
  }
  return out;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

}  // namespace

TableReader::TableReader(const toml::table& table, std::string prefix, std::string file)
    : table_(&table), prefix_(std::move(prefix)), file_(std::move(file)) {}

std::string TableReader::path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

std::string TableReader::location(const toml::node* n) const {
  const toml::node* at = n != nullptr ? n : table_;
  const auto& src = at->source();
  if (src.begin.line > 0) {
    return file_ + ":" + std::to_string(src.begin.line) + ": ";
  }
  return file_ + ": ";
}

void TableReader::fail(std::string_view key, const std::string& what) const {
  const toml::node* n = table_->get(key);
  throw ScenarioError(location(n) + path(key) + " " + what);
}

bool TableReader::has(std::string_view key) const {
  return table_->get(key) != nullptr;
}

void TableReader::known(std::initializer_list<std::string_view> keys) {
  for (const auto k : keys) {
    used_.insert(std::string(k));
  }
}

const toml::node* TableReader::get(std::string_view key) {
  used_.insert(std::string(key));
  return table_->get(key);
}

const toml::node& TableReader::require(std::string_view key) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    throw ScenarioError(location(nullptr) + "missing required key " + path(key));
  }
  return *n;
}

double TableReader::to_number(std::string_view key, const toml::node& n, Range r,
                              const std::string& shown_key) const {
  double v = 0.0;
  if (const auto x = n.value<double>(); x && !n.is_string() && !n.is_boolean()) {
    v = *x;
  } else if (const auto* s = n.as_string()) {
    try {
      const Expression e = Expression::parse(s->get());
      if (!e.is_constant()) {
        throw ScenarioError(location(&n) + shown_key + " = " + show_node(n) +
                            ": expected a constant, not an expression of t");
      }
      v = e(0.0);
    } catch (const ExpressionError& err) {
      throw ScenarioError(location(&n) + shown_key + ": " + err.what());
    }
  } else {
    throw ScenarioError(location(&n) + shown_key + " = " + show_node(n) + " is " + type_name(n) +
                        "; expected a number");
  }
  if (!std::isfinite(v) || v < r.lo || v > r.hi) {
    const std::string unit =
        (r.unit != nullptr && *r.unit != '\0') ? std::string(" (") + r.unit + ")" : "";
    throw ScenarioError(location(&n) + shown_key + " = " + show(v) + " is out of range: expected " +
                        show(r.lo) + " <= " + std::string(key) + " <= " + show(r.hi) + unit);
  }
  return v;
}

double TableReader::number(std::string_view key, Range r) {
  return to_number(key, require(key), r, path(key));
}

double TableReader::number_or(std::string_view key, double fallback, Range r) {
  const toml::node* n = get(key);
  return n == nullptr ? fallback : to_number(key, *n, r, path(key));
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const toml::node& n = require(key);
  const auto* i = n.as_integer();
  if (i == nullptr) {
    throw ScenarioError(location(&n) + path(key) + " = " + show_node(n) + " is " + type_name(n) +
                        "; expected an integer");
  }
  const std::int64_t v = i->get();
  if (v < lo || v > hi) {
    throw ScenarioError(location(&n) + path(key) + " = " + std::to_string(v) +
                        " is out of range: expected " + std::to_string(lo) +
                        " <= " + std::string(key) + " <= " + std::to_string(hi));
  }
  return v;
}

std::int64_t TableReader::integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                     std::int64_t hi) {
  return has(key) ? integer(key, lo, hi) : (used_.insert(std::string(key)), fallback);
}

bool TableReader::boolean_or(std::string_view key, bool fallback) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    return fallback;
  }
  const auto* b = n->as_boolean();
  if (b == nullptr) {
    throw ScenarioError(location(n) + path(key) + " = " + show_node(*n) + " is " + type_name(*n) +
                        "; expected true or false");
  }
  return b->get();
}

std::string TableReader::string(std::string_view key) {
  const toml::node& n = require(key);
  const auto* s = n.as_string();
  if (s == nullptr) {
    throw ScenarioError(location(&n) + path(key) + " = " + show_node(n) + " is " + type_name(n) +
                        "; expected a string");
  }
  return s->get();
}

std::string TableReader::string_or(std::string_view key, std::string fallback) {
  return has(key) ? string(key) : (used_.insert(std::string(key)), std::move(fallback));
}

std::string TableReader::choice(std::string_view key,
                                std::initializer_list<std::string_view> options) {
  std::string v = string(key);
  for (const auto o : options) {
    if (v == o) {
      return v;
    }
  }
  std::string list;
  for (const auto o : options) {
    list += (list.empty() ? "" : ", ") + std::string(o);
  }
  throw ScenarioError(location(table_->get(key)) + path(key) + " = \"" + v +
                      "\" is not allowed: expected one of " + list);
}

std::string TableReader::choice_or(std::string_view key, std::string fallback,
                                   std::initializer_list<std::string_view> options) {
  return has(key) ? choice(key, options) : (used_.insert(std::string(key)), std::move(fallback));
}

std::vector<std::string> TableReader::strings_or(std::string_view key,
                                                 std::vector<std::string> fallback) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    return fallback;
  }
  const auto* a = n->as_array();
  if (a == nullptr) {
    throw ScenarioError(location(n) + path(key) + " = " + show_node(*n) + " is " + type_name(*n) +
                        "; expected an array of strings");
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* s = a->get(i)->as_string();
    if (s == nullptr) {
      throw ScenarioError(location(a->get(i)) + path(key) + "[" + std::to_string(i + 1) + "] is " +
                          type_name(*a->get(i)) + "; expected a string");
    }
    out.push_back(s->get());
  }
  return out;
}

std::vector<double> TableReader::numbers(std::string_view key, std::size_t size, Range r) {
  const toml::node& n = require(key);
  const auto* a = n.as_array();
  if (a == nullptr) {
    throw ScenarioError(location(&n) + path(key) + " = " + show_node(n) + " is " + type_name(n) +
                        "; expected an array of numbers");
  }
  if (size != 0 && a->size() != size) {
    throw ScenarioError(location(&n) + path(key) + " has " + std::to_string(a->size()) +
                        " values; expected " + std::to_string(size));
  }
  std::vector<double> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.push_back(to_number(key, *a->get(i), r, path(key) + "[" + std::to_string(i + 1) + "]"));
  }
  return out;
}

std::vector<double> TableReader::numbers_or(std::string_view key, std::vector<double> fallback,
                                            std::size_t size, Range r) {
  return has(key) ? numbers(key, size, r) : (used_.insert(std::string(key)), std::move(fallback));
}

std::vector<const toml::node*> TableReader::raw_array(std::string_view key) {
  const toml::node& n = require(key);
  const auto* a = n.as_array();
  if (a == nullptr || a->empty()) {
    throw ScenarioError(location(&n) + path(key) + " is " + type_name(n) +
                        "; expected a non-empty array of values");
  }
  std::vector<const toml::node*> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node* v = a->get(i);
    if (v->is_table() || v->is_array()) {
      throw ScenarioError(location(v) + path(key) + "[" + std::to_string(i + 1) + "] is " +
                          type_name(*v) + "; expected a number, string or boolean");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::vector<double>> TableReader::matrix(std::string_view key, Range r) {
  const toml::node& n = require(key);
  const auto* a = n.as_array();
  if (a == nullptr) {
    throw ScenarioError(location(&n) + path(key) + " is " + type_name(n) +
                        "; expected an array of rows");
  }
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* row = a->get(i)->as_array();
    const std::string row_key = path(key) + "[" + std::to_string(i + 1) + "]";
    if (row == nullptr) {
      throw ScenarioError(location(a->get(i)) + row_key + " is " + type_name(*a->get(i)) +
                          "; expected an array of numbers");
    }
    std::vector<double> values;
    values.reserve(row->size());
    for (std::size_t j = 0; j < row->size(); ++j) {
      values.push_back(
          to_number(key, *row->get(j), r, row_key + "[" + std::to_string(j + 1) + "]"));
    }
    out.push_back(std::move(values));
  }
  return out;
}

std::vector<Expression> TableReader::expressions(std::string_view key, std::size_t size,
                                                 const std::map<std::string, double>& constants,
                                                 int derivatives) {
  const toml::node& n = require(key);
  const auto* a = n.as_array();
  if (a == nullptr) {
    throw ScenarioError(
        location(&n) + path(key) + " is " + type_name(n) +
        "; expected an array of expressions of t, e.g. [\"0.8\", \"0.8*sin(f*t)\"]");
  }
  if (size != 0 && a->size() != size) {
    throw ScenarioError(location(&n) + path(key) + " has " + std::to_string(a->size()) +
                        " entries; expected " + std::to_string(size));
  }
  std::vector<Expression> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& item = *a->get(i);
    const std::string k = path(key) + "[" + std::to_string(i + 1) + "]";
    if (const auto* s = item.as_string()) {
      try {
        out.push_back(Expression::parse(s->get(), constants));
        Expression d = out.back();
        for (int order = 0; order < derivatives; ++order) {
          d = d.derivative();
        }
      } catch (const ExpressionError& e) {
        throw ScenarioError(location(&item) + k + ": " + e.what());
      }
    } else if (const auto v = item.value<double>(); v && !item.is_boolean()) {
      out.push_back(Expression::constant(*v));
    } else {
      throw ScenarioError(location(&item) + k + " = " + show_node(item) + " is " + type_name(item) +
                          "; expected an expression string or a number");
    }
  }
  return out;
}

std::map<std::string, double> TableReader::constants() {
  std::map<std::string, double> out;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    used_.insert(key);
    out[key] = to_number(key, v, Range{-1e12, 1e12}, path(key));
  }
  return out;
}

TableReader TableReader::table(std::string_view key) {
  const toml::node& n = require(key);
  const auto* t = n.as_table();
  if (t == nullptr) {
    throw ScenarioError(location(&n) + path(key) + " is " + type_name(n) + "; expected a table");
  }
  return {*t, path(key), file_};
}

std::optional<TableReader> TableReader::optional_table(std::string_view key) {
  if (!has(key)) {
    used_.insert(std::string(key));
    return std::nullopt;
  }
  return table(key);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const toml::node& n = require(key);
  const auto* a = n.as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    throw ScenarioError(location(&n) + path(key) + " is " + type_name(n) +
                        "; expected an array of tables ([[" + path(key) + "]])");
  }
  std::vector<TableReader> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(*a->get(i)->as_table(), path(key) + "." + std::to_string(i), file_);
  }
  return out;
}

void TableReader::finish() const {
  std::string allowed;
  for (const auto& u : used_) {
    allowed += (allowed.empty() ? "" : ", ") + u;
  }
  for (const auto& [k, v] : *table_) {
    if (!used_.contains(k.str())) {
      throw ScenarioError(location(&v) + "unknown key " + path(k.str()) +
                          (allowed.empty() ? std::string(" (this table takes no keys)")
                                           : " (expected one of: " + allowed + ")"));
    }
  }
}

}  // namespace antsm::sil
