#include "sil/report/case_report.hpp"

#include "sil/report/atomic_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace antsm::sil {

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  std::ostringstream s;
  if (v != 0.0 && (std::fabs(v) < 1e-2 || std::fabs(v) >= 1e4)) {
    s << std::scientific << std::setprecision(3) << v;
  } else {
    s << std::setprecision(4) << v;
  }
  return s.str();
}

const ThesisReference* reference(const CaseSpec& c, const std::string& metric) {
  for (const auto& r : c.references) {
    if (r.metric == metric) {
      return &r;
    }
  }
  return nullptr;
}

std::string value(const CaseResult& r, const std::string& key) {
  if (!r.ok) {
    return r.interrupted ? "interrupted" : "failed";
  }
  const auto it = r.metrics.find(key);
  return it == r.metrics.end() ? "missing" : num(it->second);
}

}  // namespace

std::string slug(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') {
    out.pop_back();
  }
  return out.empty() ? "case" : out;
}

namespace {

std::vector<std::string> case_groups(const Scenario& base) {
  std::vector<std::string> groups;
  for (const auto& c : base.cases) {
    if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) {
      groups.push_back(c.group);
    }
  }
  return groups;
}

/// True when any case of `group` carries a thesis value for `metric`: that metric then gets a
/// "thesis" column next to the measured ones.
bool group_has_reference(const Scenario& base, const std::string& group,
                         const std::string& metric) {
  return std::any_of(base.cases.begin(), base.cases.end(), [&](const CaseSpec& c) {
    return c.group == group && reference(c, metric) != nullptr;
  });
}

// A run-level metric (a key of the run's kind such as "teleop.error.mean" or
// "smms.squeeze_max") has one column; any other metric is per agent ("agents.<name>.<metric>").
bool run_level(const Scenario& base, const std::string& metric) {
  return metric.starts_with(std::string(kind_name(base)) + ".");
}

void write_group_header(std::ostringstream& m, const Scenario& base, const std::string& group,
                        const std::vector<std::string>& metrics) {
  m << "| case |";
  std::size_t cols = 1;
  for (const auto& metric : metrics) {
    if (group_has_reference(base, group, metric)) {
      m << " " << metric << " thesis |";
      ++cols;
    }
    if (run_level(base, metric)) {
      m << " " << metric << " ours |";
      ++cols;
      continue;
    }
    for (const auto& a : base.report.agents) {
      m << " " << metric << " " << a << " |";
      ++cols;
    }
  }
  m << "\n|";
  for (std::size_t k = 0; k < cols; ++k) {
    m << " --- |";
  }
  m << "\n";
}

void write_case_row(std::ostringstream& m, const Scenario& base, const CaseSpec& c,
                    const CaseResult& r, const std::vector<std::string>& metrics) {
  if (r.ok) {
    m << "| [" << c.name << "](" << r.dir.generic_string() << "/report.md) |";
  } else {
    m << "| " << c.name << " |";  // no folder to link
  }
  for (const auto& metric : metrics) {
    if (group_has_reference(base, c.group, metric)) {
      const ThesisReference* ref = reference(c, metric);
      m << " " << (ref != nullptr ? num(ref->value) : "") << " |";
    }
    if (run_level(base, metric)) {
      m << " " << value(r, metric) << " |";
      continue;
    }
    for (const auto& a : base.report.agents) {
      m << " " << value(r, "agents." + a + "." + metric) << " |";
    }
  }
  m << "\n";
}

void write_group_table(std::ostringstream& m, const Scenario& base,
                       const std::vector<CaseResult>& results, const std::string& group) {
  if (!group.empty()) {
    m << "## " << group << "\n\n";
  }
  const auto first = std::find_if(base.cases.begin(), base.cases.end(),
                                  [&](const CaseSpec& c) { return c.group == group; });
  const std::vector<std::string>& metrics =
      first->metrics.empty() ? base.report.metrics : first->metrics;
  write_group_header(m, base, group, metrics);
  for (std::size_t i = 0; i < base.cases.size(); ++i) {
    if (base.cases[i].group == group) {
      write_case_row(m, base, base.cases[i], results[i], metrics);
    }
  }
  m << "\n";
}

}  // namespace

std::string case_report_markdown(const Scenario& base, const std::vector<CaseResult>& results) {
  std::ostringstream m;
  m << "# " << base.name << "\n\n";
  if (!base.description.empty()) {
    m << base.description << "\n\n";
  }
  if (!base.thesis_section.empty()) {
    m << "Thesis: " << base.thesis_section << ". ";
  }
  m << "Scenario file: `" << base.file << "`, seed " << base.seed << "; " << base.cases.size()
    << " cases, errors over [" << base.metrics_from_s << ", " << base.metrics_to_s
    << "] s unless a case overrides the window.\n\n";
  if (!base.report.note.empty()) {
    m << base.report.note << "\n\n";
  }
  std::string unfinished;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].interrupted) {
      unfinished += (unfinished.empty() ? "" : ", ") + base.cases[i].name;
    }
  }
  if (!unfinished.empty()) {
    m << "**Incomplete:** the run was interrupted; these cases did not finish (no folder): "
      << unfinished << ".\n\n";
  }
  for (const auto& g : case_groups(base)) {
    write_group_table(m, base, results, g);
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].ok && !results[i].interrupted) {
      m << "**" << base.cases[i].name << " failed:** " << results[i].error << "\n\n";
    }
  }
  m << "Every case's own report, time series and plots are in its folder; `cases.csv` holds all "
       "summary values of every case.\n";
  return m.str();
}

void write_case_report(const Scenario& base, const std::vector<CaseResult>& results,
                       const std::filesystem::path& dir) {
  std::set<std::string> keys;
  for (const auto& r : results) {
    for (const auto& [k, v] : r.metrics) {
      keys.insert(k);
    }
  }
  std::ostringstream csv;
  csv << "case,group,status";
  for (const auto& k : keys) {
    csv << "," << k;
  }
  csv << "\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto quote = [](const std::string& s) {
      std::string q = "\"";
      for (const char ch : s) {
        q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      }
      return q + "\"";
    };
    csv << quote(base.cases[i].name) << "," << quote(base.cases[i].group) << ","
        << quote(results[i].ok ? "ok" : results[i].error);
    for (const auto& k : keys) {
      const auto it = results[i].metrics.find(k);
      csv << "," << (it != results[i].metrics.end() ? num(it->second) : "");
    }
    csv << "\n";
  }
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "cases.csv", csv.str());
  write_file_atomically(dir / "report.md", case_report_markdown(base, results));
}

}  // namespace antsm::sil
