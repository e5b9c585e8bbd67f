// The parts of the scenario reader that live in their own files (scenario_loader.cpp reads
// the rest): the controller table, the teleoperation table, the cases of a scenario, and the
// CAN-node wiring keys.
#pragma once

#include "firmware/model/arm_model.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil::detail {

inline constexpr Range kAnyReal{-1e9, 1e9};

ControllerSpec read_controller(TableReader r);
// Keys shared by [controller] and [teleop]: alpha (or alpha_h), kappa with [.gain], switching
// with delta.
int read_alpha(TableReader& r);
control::SwitchingGain read_gain(TableReader& r);
control::Switching read_switching(TableReader& r);
// The sliding-mode keys [teleop] and [smms] share: alpha, beta, kappa (with [.gain]), switching
// (with delta), theta0 and theta_max.
template <typename Spec>
void read_sliding_gains(TableReader& r, Spec& s) {
  s.alpha_h = read_alpha(r);
  s.beta = r.number_or("beta", 1.0, Range{1e-6, 1e6});
  s.kappa = read_gain(r);
  s.switching = read_switching(r);
  s.theta0 = r.number_or("theta0", 0.0, Range{0.0, 1e9});
  s.theta_max = r.number_or("theta_max", 1e300, Range{0.0, 1e300});
}
// A three-vector key with its fallback.
inline Vec3 read_vec3(TableReader& r, std::string_view key, const Vec3& fallback, Range range) {
  const auto v = r.numbers_or(key, {fallback(0), fallback(1), fallback(2)}, 3, range);
  return {v[0], v[1], v[2]};
}
// [teleop] (chapter 6) and its checks against the arms (empty string: consistent).
TeleopSpec read_teleop(TableReader r);
std::string check_teleop(const Scenario& s);
// [smms] (chapter 7) and its checks against the arms (empty string: consistent).
SmmsSpec read_smms(TableReader r, const std::map<std::string, double>& constants);
std::string check_smms(const Scenario& s);
// [teleop] or [smms] (a run with an operator, chapters 6-7): reads it and rejects [leader] and
// [controller]; false (nothing read) for a consensus run.
bool read_operator_run(TableReader& root, Scenario& s,
                       const std::map<std::string, double>& constants);
// A delay table (the keys of [network.delay]); `where` names it in errors.
DelaySpec read_delay_table(TableReader d, const std::string& file, const std::string& where);
std::vector<ThesisReference> read_references(std::vector<TableReader> tables);
std::vector<CaseSpec> read_cases(std::vector<TableReader> tables);
std::vector<CaseSpec> expand_case_grid(TableReader g);
void read_drive(TableReader& r, ArmSpec& a, const model::JointLimits<3>& limits);
std::string check_wiring(const Scenario& s);
// "omni" or "two_link" (a value the reader has checked), and one [[arm]] table (arm_loader.cpp).
ArmKind arm_kind(const std::string& s);
ArmSpec read_arm(TableReader r, std::size_t index, const std::map<std::string, double>& constants);
// The checks across tables of a loaded scenario; throws ScenarioError (scenario_checks.cpp).
void cross_check(Scenario& s);

}  // namespace antsm::sil::detail
