#include "sil/report/report_format.hpp"

#include "sil/report/run_report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace antsm::sil {

namespace {

std::string number(double v, int digits, bool scientific) {
  if (!std::isfinite(v)) {
    return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  }
  std::ostringstream s;
  s << (scientific ? std::scientific : std::fixed) << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

std::string sci(double v, int digits) {
  return number(v, digits, true);
}

std::string fixed(double v, int digits) {
  return number(v, digits, false);
}

std::string milli(double v) {
  return fixed(1e3 * v, 3);
}

std::string vec(const Vec3& v, int digits) {
  return "[" + fixed(v(0), digits) + ", " + fixed(v(1), digits) + ", " + fixed(v(2), digits) + "]";
}

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    s << (i > 0 ? ", " : "") << v[i];
  }
  s << "]";
  return s.str();
}

const char* yes(bool b) {
  return b ? "yes" : "no";
}

void put_box(std::map<std::string, double>& v, const std::string& prefix, const BoxStats& b) {
  v[prefix + ".mean"] = b.mean;
  v[prefix + ".stddev"] = b.stddev;
  v[prefix + ".median"] = b.median;
  v[prefix + ".max"] = b.max;
  v[prefix + ".min"] = b.min;
}

void box_row(std::ostream& m, const std::string& label, const BoxStats& b, double scale,
             const std::string& thesis) {
  const auto f = [&](double v) { return fixed(scale * v, 3); };
  m << "| " << label << " | " << f(b.mean) << " | " << f(b.stddev) << " | " << f(b.median) << " | "
    << f(b.max) << " | " << f(b.min) << " | " << thesis << " |\n";
}

void write_page_head(std::ostream& m, const Scenario& sc, const RunResult& r,
                     const std::string& what) {
  m << "# " << sc.name << (what.empty() ? "" : " (" + what + ")") << "\n\n";
  if (!sc.description.empty()) {
    m << sc.description << "\n\n";
  }
  if (!sc.thesis_section.empty()) {
    m << "Thesis: " << sc.thesis_section << ". ";
  }
  m << "Scenario file: `" << sc.file << "`, seed " << sc.seed << ".";
  if (!sc.overrides.empty()) {
    m << " Overrides:";
    for (const auto& o : sc.overrides) {
      m << " `" << o << "`";
    }
  }
  m << "\n\nSimulated " << fixed(r.simulated_s, 2) << " s in " << fixed(r.wall_s, 2) << " s wall ("
    << fixed(r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0, 0) << "x real time); control period "
    << sc.control_period_s * 1e3 << " ms, physics step " << sc.physics_step_s * 1e3
    << " ms; metrics over [" << sc.metrics_from_s << ", " << sc.metrics_to_s << "] s; "
    << (sc.wiring == Wiring::kNodes ? "the controllers ran inside the CAN nodes"
                                    : "the laws were called directly (no CAN nodes)")
    << ".\n\n";
}

std::string thesis_reference_section(const Scenario& sc, const RunResult& r) {
  if (sc.references.empty()) {
    return "";
  }
  std::ostringstream m;
  m << "## Against the thesis\n\n| quantity | thesis | ours | unit |\n| --- | --- | --- | --- |\n";
  const auto values = summary_values(sc, r);
  for (const auto& ref : sc.references) {
    const auto it = values.find(ref.metric);
    m << "| " << ref.label << " | " << sci(ref.value) << " | "
      << (it != values.end() ? sci(it->second) : "missing: " + ref.metric) << " | " << ref.unit
      << " |\n";
  }
  m << "\n";
  return m.str();
}

namespace report_format_links {
namespace {

// Why packets were rejected and when a sender went silent (the authenticated link), one line
// per link that has either; nothing when every link was healthy.
void write_link_security(std::ostream& m, const RunResult& r) {
  for (const auto& l : r.links) {
    std::string reasons;
    for (std::size_t k = 1; k < l.rejected_by.size(); ++k) {
      if (l.rejected_by[k] > 0) {
        reasons += (reasons.empty() ? "" : ", ") +
                   std::string(protocol::packet_error_name(static_cast<protocol::PacketError>(k))) +
                   " " + std::to_string(l.rejected_by[k]);
      }
    }
    if (!reasons.empty()) {
      m << "\n- " << l.from << " -> " << l.to << ": rejected " << reasons;
    }
    for (const SilenceSpan& s : l.silences) {
      m << "\n- " << l.from << " -> " << l.to << ": " << l.from << " silent from "
        << fixed(s.silent_s, 3) << " s ("
        << (l.silence_drop ? "the law dropped its term" : "the law held its last state") << "), "
        << (s.heard_s >= 0.0 ? "heard again at " + fixed(s.heard_s, 3) + " s"
                             : std::string("not heard again"));
    }
  }
  bool any = false;
  for (const auto& l : r.links) {
    any = any || !l.silences.empty() || l.rejected > 0;
  }
  if (any) {
    m << "\n";
  }
}

}  // namespace
}  // namespace report_format_links

using report_format_links::write_link_security;

void write_network_table(std::ostream& m, const RunResult& r) {
  m << "| link | weight | sent | loss rate | mean burst | delay min / mean / max (ms) | max "
       "equivalent delay (ms) | out of order | rejected |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& l : r.links) {
    m << "| " << l.from << " -> " << l.to << " | " << l.weight << " | " << l.stats.sent << " | "
      << fixed(100.0 * l.stats.loss_rate(), 2) << "% | " << fixed(l.stats.mean_burst(), 2) << " | "
      << fixed(1e3 * l.stats.delay_min_s, 2) << " / " << fixed(1e3 * l.stats.mean_delay_s(), 2)
      << " / " << fixed(1e3 * l.stats.delay_max_s, 2) << " | " << fixed(1e3 * l.max_age_s, 1)
      << " | " << l.stale << " | " << l.rejected << " |\n";
  }
  write_link_security(m, r);
}

void write_bus_section(std::ostream& m, const RunResult& r) {
  if (r.agents.empty() || !r.agents.front().bus) {
    m << "\n## CAN buses\n\nDirect wiring: the laws were called without the CAN nodes.\n";
    return;
  }
  m << "\n## CAN buses\n\nEach arm's controller ran in its arm-controller node; joint state "
       "and torques crossed the arm's bus (1 SYNC, one feedback PDO per joint and one shared "
       "command PDO per period).\n\n"
    << "| agent | bus load | frames | arm fault | loop overruns | stale steps | tx refused | "
       "rx overruns | watchdog expiries | rejected frames |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& a : r.agents) {
    if (!a.bus) {
      continue;
    }
    const NodeBusStats& b = *a.bus;
    m << "| " << a.name << " | " << fixed(100.0 * b.load, 1) << "% | " << b.frames << " | "
      << name_of(b.fault) << " | " << b.overruns << " | " << b.stale_steps << " | " << b.tx_failures
      << " | " << b.rx_overruns << " | " << b.watchdog_expiries << " | " << b.rejected_frames
      << " |\n";
  }
}

void write_divergence(std::ostream& m, const AgentResult& a) {
  if (a.diverged) {
    m << "\n**" << a.name << " diverged** (non-finite plant state).\n\n";
  }
}

}  // namespace antsm::sil
