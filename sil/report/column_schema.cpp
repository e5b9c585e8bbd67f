#include "sil/report/column_schema.hpp"

#include "sil/report/matlab_names.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>
#include <span>
#include <sstream>

namespace antsm::sil {

namespace {

// One pattern of a kind's column names. In a pattern '#' stands for one or more digits (a joint
// index) and '%' for one axis letter x, y or z; the description's '#' and '%' are replaced by
// what they matched, in order. full_pose is the unit in the full-pose task space when it
// differs from unit (the sliding-mode quantities of consensus_columns.cpp).
struct Entry {
  std::string_view pattern;
  std::string_view unit;
  std::string_view full_pose;
  std::string_view description;
};

// t_s and the leader of chapters 4-5 (consensus_columns.cpp).
constexpr std::array<Entry, 2> kConsensusGlobal{{
    {"t_s", "s", "", "simulated time t"},
    {"L_%", "m", "", "virtual leader position p_0, % (world frame)"},
}};

// "<arm>_" + these. The sliding-mode quantities follow the law in firmware/control: s = e_p +
// beta e_v^alpha (4.17)/(5.15) has the unit of e_p; kappa, B_ae, B_tv enter the braces of
// (4.18)/(5.16), a task-space acceleration; Theta_hat Phi is the force that M_bar^M+ (1/kg)
// turns into one, Phi = 1 + ||x||_1 + ||x_dot||_1^2 of (3.29) taken as a number. In the full
// pose the quaternion components are dimensionless (rates 1/s).
constexpr std::array<Entry, 19> kConsensusArm{{
    {"q#", "rad", "", "joint # angle (true)"},
    {"%", "m", "", "end-effector position p_i, % (world frame, true)"},
    {"e", "m", "", "position error ||p_i - p_0|| to the leader"},
    {"eo", "1", "", "orientation error ||xi_i (x) xi_0* -+ xi^I|| (Lemma 3.2, unit quaternions)"},
    {"tau#", "N m", "", "joint # torque applied"},
    {"s", "m", "mixed(m,1)", "||s||, sliding surface s = e_p + beta e_v^alpha (4.17), (5.15)"},
    {"kappa", "m/s^2", "mixed(m/s^2,1/s^2)", "switching gain kappa(t) of (4.18), (5.19)-(5.20)"},
    {"theta", "N", "mixed(N,N m)",
     "adaptive estimate Theta_hat of (5.17); Theta_hat Phi bounds a task-space force, Phi (3.29) "
     "taken as a number"},
    {"Bsd", "m/s", "mixed(m/s,1/s)", "compensatory bound B_sd (5.7), self-delay velocity error"},
    {"Bae", "m/s^2", "mixed(m/s^2,1/s^2)", "compensatory bound B_ae (5.12), acceleration estimate"},
    {"Btv", "m/s^2", "mixed(m/s^2,1/s^2)", "compensatory bound B_tv (5.14), delay variation"},
    {"varpi", "1", "", "energy index varpi (4.35), 0..1 (1: little stored energy)"},
    {"E", "J", "", "stored energy ||E|| of the last window (4.34)"},
    {"R#", "rad^2", "", "estimated measurement-noise variance R of joint # (4.3)"},
    {"R#_ref", "rad^2", "", "true measurement-noise variance of joint # (noise_std^2)"},
    {"Vq#", "rad^2/s", "", "estimated process-noise intensity of joint # position (diag V)"},
    {"qd_err", "rad/s", "", "||q_dot_hat - q_dot||, velocity error of the CD-UKF"},
    {"qm#", "rad", "", "joint # angle as measured (encoder, noise)"},
    {"qhat#", "rad", "", "joint # angle estimated by the CD-UKF"},
}};

// "<from>_to_<to>_" + these (from: an arm or L, the leader).
constexpr std::array<Entry, 3> kConsensusLink{{
    {"age_ms", "ms", "",
     "equivalent delay: age of the newest packet in the inbox (NaN before the first)"},
    {"lost", "1", "", "1 if the link's last packet was lost, else 0"},
    {"omega", "1", "", "neighbour-selection weight Omega_j of Theorem 4.2"},
}};

// Chapter 6 (teleop_run.cpp): the kind's own columns, then "<master>_"/"<slave>_" + the
// per-arm ones. The laws are in the end-effector position space (sliding_law.hpp).
constexpr std::array<Entry, 6> kTeleopGlobal{{
    {"t", "s", "", "simulated time t"},
    {"fe_%", "N", "", "environment force f_e on the slave (its force sensor), %"},
    {"fhat_%", "N", "",
     "environment force the master feeds (6.9): predicted (6.8) or transmitted, %"},
    {"fh_%", "N", "", "operator force f_h on the master, %"},
    {"T1_age_ms", "ms", "", "age of the newest master packet at the slave (T1; 0 before)"},
    {"T2_age_ms", "ms", "", "age of the newest slave packet at the master (T2; 0 before)"},
}};

constexpr std::array<Entry, 8> kTeleopArm{{
    {"%", "m", "", "end-effector position, % (world frame, true)"},
    {"r_%", "m", "", "master's impedance reference x_r (6.9), %"},
    {"e_%", "m", "", "slave position error x_s - x_m, %"},
    {"tau#", "N m", "", "joint # torque applied"},
    {"s_norm", "m", "",
     "||s||, sliding surface s = e_p + beta e_v^alpha (6.11), (6.17); 0 for the P-like law"},
    {"theta", "N", "",
     "adaptive estimate Theta_hat (Theorem 6.1, (6.19)); Theta_hat Phi bounds a task-space "
     "force, Phi (3.29) taken as a number"},
    {"Bsd", "m/s", "", "self-delay bound B_sd (6.15)"},
    {"Ba", "m/s^2", "", "acceleration bound B_a (6.16)"},
}};

// Chapter 7 (smms_metrics.cpp, smms_run.hpp): fixed names; m_ master, l_ leader, f_
// follower, obj_ object. The laws are in the six-dimensional twist space (pose_law.hpp).
constexpr std::array<Entry, 30> kSmms{{
    {"t", "s", "", "simulated time t"},
    {"m_%", "m", "", "master end-effector position, % (world frame)"},
    {"m_r_%", "m", "", "master reference position x_r (7.3), %"},
    {"m_ea_%", "1", "", "master orientation error e^a to x_r (7.9), = sin(angle)/2 n, %"},
    {"obj_%", "m", "", "object position (the leader's grasp (7.20)-(7.21)), %"},
    {"obj_ea_%", "1", "", "object orientation error e^a to its desired pose (7.9), %"},
    {"l_%", "m", "", "leader end-effector position, % (world frame)"},
    {"f_%", "m", "", "follower end-effector position, % (world frame)"},
    {"hO_f%", "N", "", "object wrench h_O (7.15), force %"},
    {"hO_t%", "N m", "", "object wrench h_O (7.15), torque %"},
    {"hL_f%", "N", "", "wrench allocated to the leader (Lemma 7.1), force %"},
    {"hL_t%", "N m", "", "wrench allocated to the leader (Lemma 7.1), torque %"},
    {"hF_f%", "N", "", "wrench allocated to the follower (Lemma 7.1), force %"},
    {"hF_t%", "N m", "", "wrench allocated to the follower (Lemma 7.1), torque %"},
    {"tadd_%", "N m", "", "additional torque Delta x f_O (Lemma 7.1), %"},
    {"fint_%", "N", "", "internal force at the leader's contact (7.37), %"},
    {"tint_%", "N m", "", "internal torque at the leader's contact (7.37), %"},
    {"h0_f%", "N", "", "force the leader applies to the object, %"},
    {"hhat_f%", "N", "", "master's prediction of the leader's force (7.7), %"},
    {"m_tau#", "N m", "", "master joint # torque applied"},
    {"l_tau#", "N m", "", "leader joint # torque applied"},
    {"f_tau#", "N m", "", "follower joint # torque applied"},
    {"m_theta", "mixed(N,N m)", "", "master Theta_hat (7.12); bounds a wrench, Phi a number"},
    {"l_theta", "mixed(N,N m)", "", "leader Theta_hat (7.31); bounds a wrench, Phi a number"},
    {"f_theta", "mixed(N,N m)", "", "follower Theta_hat (7.36); bounds a wrench, Phi a number"},
    {"l_Bsd", "mixed(m/s,rad/s)", "", "leader self-delay bound B_sd (7.28)-(7.30)"},
    {"f_Bsd", "mixed(m/s,rad/s)", "", "follower self-delay bound B_sd (7.33)-(7.35)"},
    {"Tm0_age_ms", "ms", "", "age of the newest master packet at the leader (T_m0; 0 before)"},
    {"T0m_age_ms", "ms", "", "age of the newest leader packet at the master (T_0m; 0 before)"},
    {"Ti0_age_ms", "ms", "", "age of the newest leader packet at the follower (T_i0; 0 before)"},
}};

// A full match of text against pattern; what '#' and '%' matched, in order.
std::optional<std::vector<std::string_view>> match(std::string_view pattern,
                                                   std::string_view text) {
  std::vector<std::string_view> captures;
  std::size_t t = 0;
  for (const char p : pattern) {
    if (p == '#') {
      const std::size_t from = t;
      while (t < text.size() && std::isdigit(static_cast<unsigned char>(text[t])) != 0) {
        ++t;
      }
      if (t == from) {
        return std::nullopt;
      }
      captures.push_back(text.substr(from, t - from));
    } else if (p == '%') {
      if (t >= text.size() || std::string_view("xyz").find(text[t]) == std::string_view::npos) {
        return std::nullopt;
      }
      captures.push_back(text.substr(t, 1));
      ++t;
    } else {
      if (t >= text.size() || text[t] != p) {
        return std::nullopt;
      }
      ++t;
    }
  }
  if (t != text.size() || pattern.empty()) {
    return std::nullopt;
  }
  return captures;
}

std::optional<ColumnInfo> find_entry(std::span<const Entry> table, std::string_view name,
                                     SchemaSpace space) {
  for (const Entry& e : table) {
    const auto captures = match(e.pattern, name);
    if (!captures) {
      continue;
    }
    ColumnInfo info;
    info.unit = space == SchemaSpace::kFullPose && !e.full_pose.empty() ? e.full_pose : e.unit;
    std::size_t next = 0;
    for (const char c : e.description) {
      if ((c == '#' || c == '%') && next < captures->size()) {
        info.description += (*captures)[next++];
      } else {
        info.description += c;
      }
    }
    return info;
  }
  return std::nullopt;
}

bool is_arm(std::string_view name, const SchemaContext& ctx) {
  return std::ranges::find(ctx.arms, name) != ctx.arms.end();
}

// The rests of column after an arm prefix "<arm>_": with known arms the longest arm first,
// otherwise after every '_'.
std::vector<std::string_view> arm_rests(std::string_view column, const SchemaContext& ctx) {
  std::vector<std::string_view> rests;
  if (ctx.arms.empty()) {
    for (std::size_t p = column.find('_'); p != std::string_view::npos;
         p = column.find('_', p + 1)) {
      rests.push_back(column.substr(p + 1));
    }
    return rests;
  }
  std::vector<std::string_view> arms(ctx.arms.begin(), ctx.arms.end());
  std::ranges::sort(arms,
                    [](std::string_view a, std::string_view b) { return a.size() > b.size(); });
  for (const std::string_view a : arms) {
    if (column.size() > a.size() + 1 && column.starts_with(a) && column[a.size()] == '_') {
      rests.push_back(column.substr(a.size() + 1));
    }
  }
  return rests;
}

std::optional<ColumnInfo> find_per_arm(std::span<const Entry> table, std::string_view column,
                                       const SchemaContext& ctx) {
  for (const std::string_view rest : arm_rests(column, ctx)) {
    if (auto info = find_entry(table, rest, ctx.space)) {
      return info;
    }
  }
  return std::nullopt;
}

// "<from>_to_<to>_<quantity>" with from an arm or L and to an arm (any names without arms).
std::optional<ColumnInfo> find_link(std::string_view column, const SchemaContext& ctx) {
  for (const Entry& e : kConsensusLink) {
    const std::size_t n = e.pattern.size() + 1;
    if (column.size() <= n || !column.ends_with(e.pattern) || column[column.size() - n] != '_') {
      continue;
    }
    const std::string_view head = column.substr(0, column.size() - n);
    for (std::size_t p = head.find("_to_"); p != std::string_view::npos;
         p = head.find("_to_", p + 1)) {
      const std::string_view from = head.substr(0, p);
      const std::string_view to = head.substr(p + 4);
      const bool ok = ctx.arms.empty() ? !from.empty() && !to.empty()
                                       : (from == "L" || is_arm(from, ctx)) && is_arm(to, ctx);
      if (ok) {
        return ColumnInfo{std::string(e.unit), std::string(from) + " to " + std::string(to) + ": " +
                                                   std::string(e.description)};
      }
    }
  }
  return std::nullopt;
}

std::optional<ColumnInfo> lookup(std::string_view column, const SchemaContext& ctx) {
  if (ctx.kind == "consensus") {
    if (auto g = find_entry(kConsensusGlobal, column, ctx.space)) {
      return g;
    }
    if (auto l = find_link(column, ctx)) {
      return l;
    }
    return find_per_arm(kConsensusArm, column, ctx);
  }
  if (ctx.kind == "teleop") {
    if (auto g = find_entry(kTeleopGlobal, column, ctx.space)) {
      return g;
    }
    return find_per_arm(kTeleopArm, column, ctx);
  }
  if (ctx.kind == "smms") {
    return find_entry(kSmms, column, ctx.space);
  }
  throw std::invalid_argument("column schema: unknown run kind '" + ctx.kind +
                              "'; expected consensus, teleop or smms");
}

}  // namespace

SchemaContext schema_context(const Scenario& sc) {
  SchemaContext ctx;
  ctx.kind = kind_name(sc);
  if (const auto* c = std::get_if<ConsensusSpec>(&sc.run)) {
    ctx.space = c->controller.task_dim == 3 ? SchemaSpace::kPosition : SchemaSpace::kFullPose;
  } else if (std::holds_alternative<SmmsSpec>(sc.run)) {
    ctx.space = SchemaSpace::kFullPose;
  }
  for (const ArmSpec& a : sc.arms) {
    ctx.arms.push_back(a.name);
  }
  return ctx;
}

ColumnInfo column_info(std::string_view column, const SchemaContext& ctx) {
  if (auto info = lookup(column, ctx)) {
    return *std::move(info);
  }
  throw UnknownColumnError("time-series column '" + std::string(column) + "' of a " + ctx.kind +
                           " run has no entry in the column schema; expected a name of "
                           "sil/report/column_schema.cpp's " +
                           ctx.kind + " table (sil/report/README.md)");
}

std::vector<ColumnSchema> column_schema(const SchemaContext& ctx,
                                        const std::vector<std::string>& columns) {
  const std::vector<std::string> fields = matlab_field_names(columns);
  std::vector<ColumnSchema> schema;
  schema.reserve(columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) {
    schema.push_back({columns[i], fields[i], column_info(columns[i], ctx)});
  }
  return schema;
}

std::string schema_json(const Scenario& sc, const std::vector<ColumnSchema>& schema) {
  toml::array columns;
  for (const ColumnSchema& c : schema) {
    columns.push_back(toml::table{{"name", c.column},
                                  {"unit", c.info.unit},
                                  {"description", c.info.description},
                                  {"mat_field", c.mat_field}});
  }
  const toml::table root{{"format", "antsm-timeseries-schema/1"},
                         {"file", "timeseries.csv"},
                         {"mat_file", "run.mat"},
                         {"kind", kind_name(sc)},
                         {"scenario", sc.name},
                         {"units",
                          "SI; 1: dimensionless or a 0/1 flag; mixed(a,b): a norm or bound over a "
                          "full-pose vector, position part in a, orientation part in b"},
                         {"columns", columns}};
  std::ostringstream s;
  s << toml::json_formatter{root} << "\n";
  return s.str();
}

}  // namespace antsm::sil
