#include "sil/report/non_finite.hpp"

#include "sil/report/run_report.hpp"
#include "sil/sim/leader.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace antsm::sil {

namespace {

std::string value_text(double v) {
  return std::isnan(v) ? "NaN" : (v > 0 ? "inf" : "-inf");
}

std::string seconds(double t) {
  std::ostringstream s;
  s << t;
  return s.str();
}

struct Finding {
  double t_s;
  std::string what;
};

// The first value of the time series the rule refuses.
std::optional<Finding> table_finding(const CsvTable& t) {
  const std::size_t columns = t.column_count();
  std::vector<bool> delay(columns);
  std::vector<bool> seen(columns);  // a finite value seen
  for (std::size_t c = 0; c < columns; ++c) {
    delay[c] = std::string_view(t.columns()[c]).ends_with("_age_ms");
  }
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const double v = t.at(r, c);
      // A link's delay is NaN until its first packet.
      const bool before_first_packet = delay[c] && std::isnan(v) && !seen[c];
      if (std::isfinite(v)) {
        seen[c] = true;
      } else if (!before_first_packet) {
        return Finding{t.at(r, 0), t.columns()[c] + " is " + value_text(v) +
                                       " at t = " + seconds(t.at(r, 0)) +
                                       " s (the first non-finite value of the time series)"};
      }
    }
  }
  return std::nullopt;
}

// The expressions of t a run evaluates as it goes, by key, with the derivatives it takes.
struct Source {
  std::string key;
  const Expression* e;
  int derivatives;
};

std::vector<Source> sources(const Scenario& sc) {
  std::vector<Source> out;
  const auto add = [&](const std::string& key, const std::vector<Expression>& v, int d) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      out.push_back({key + "[" + std::to_string(k + 1) + "]", &v[k], d});
    }
  };
  if (const auto* c = std::get_if<ConsensusSpec>(&sc.run)) {
    add("leader.q", c->leader.joint, 2);
    add("leader.position", c->leader.position, 2);
  }
  if (const auto* s = std::get_if<SmmsSpec>(&sc.run)) {
    add("smms.desired_joints", s->desired_joints, 0);
  }
  for (std::size_t i = 0; i < sc.arms.size(); ++i) {
    add("arm." + std::to_string(i) + ".human_force", sc.arms[i].human_force, 0);
  }
  return out;
}

// "; leader.q[1] = "sqrt(0.5-t)" is NaN there" for the first expression of the scenario (or
// derivative the run takes of it) that is not finite at t, else nothing.
std::string expression_hint(const Scenario& sc, double t) {
  constexpr std::array<const char*, 3> kWhat{"", "the time derivative of ",
                                             "the second time derivative of "};
  for (const Source& s : sources(sc)) {
    Expression e = *s.e;
    for (int d = 0; d <= s.derivatives; ++d) {
      if (d > 0) {
        e = e.derivative();
      }
      if (const double v = e(t); !std::isfinite(v)) {
        return std::string("; ") + kWhat.at(static_cast<std::size_t>(d)) + s.key + " = \"" +
               s.e->text() + "\" is " + value_text(v) + " there";
      }
    }
  }
  return "";
}

// What of the leader's state is not finite at t (its control period), e.g. "L_y is NaN at
// t = 0.501 s (the leader)" or "the rate of L_x is -inf at t = 0.5 s (the leader's velocity,
// sent to the followers)".
std::string leader_finding(const LeaderSpec& spec, double t) {
  const control::AgentState s = LeaderTrajectory(spec).at(t);
  const std::array<std::pair<const Vec7*, const char*>, 3> parts{{
      {&s.pose, ""},
      {&s.pose_rate, "the rate of "},
      {&s.pose_accel, "the acceleration of "},
  }};
  constexpr std::array<const char*, 7> kNames{"L_x", "L_y", "L_z", "xi_w", "xi_x", "xi_y", "xi_z"};
  for (const auto& [v, what] : parts) {
    for (int i = 0; i < 7; ++i) {
      if (!std::isfinite((*v)(i))) {
        return std::string(what) + "the leader's " + kNames.at(static_cast<std::size_t>(i)) +
               " is " + value_text((*v)(i)) + " at t = " + seconds(t) +
               " s (its state is sent to the followers every control period)";
      }
    }
  }
  return "the leader's state is not finite at t = " + seconds(t) + " s";
}

bool undefined_by_design(const std::string& key, double v, const RunResult& r) {
  if (!std::isnan(v)) {
    return false;
  }
  if (key.starts_with("teleop.force_error.")) {
    const auto* t = std::get_if<TeleopResult>(&r.detail);
    return t != nullptr && !t->force_channel;
  }
  constexpr std::string_view kSettling = ".transition.settling_s";
  if (key.starts_with("agents.") && key.ends_with(kSettling)) {
    const std::string name = key.substr(7, key.size() - 7 - kSettling.size());
    for (const AgentResult& a : r.agents) {
      if (a.name == name) {
        return !a.transition.settled;
      }
    }
  }
  return false;
}

}  // namespace

std::optional<std::string> non_finite_finding(const Scenario& sc, const RunResult& r,
                                              const CsvTable& timeseries) {
  std::optional<Finding> first = table_finding(timeseries);
  if (const auto* c = std::get_if<ConsensusResult>(&r.detail);
      c != nullptr && c->leader_non_finite_s) {
    const double t = *c->leader_non_finite_s;
    if (!first || t <= first->t_s) {
      first = Finding{t, leader_finding(spec_of<ConsensusSpec>(sc).leader, t)};
    }
  }
  if (first) {
    return first->what + expression_hint(sc, first->t_s);
  }
  for (const auto& [key, v] : summary_values(sc, r)) {
    if (!std::isfinite(v) && !undefined_by_design(key, v, r)) {
      return "the summary metric " + key + " is " + value_text(v) +
             " (every recorded value is finite)";
    }
  }
  return std::nullopt;
}

}  // namespace antsm::sil
