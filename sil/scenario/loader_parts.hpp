// The parts of the scenario reader that live in their own files (scenario_loader.cpp reads
// the rest): the controller table, the teleoperation table, the cases of a scenario, and the
// CAN-node wiring keys.
#pragma once

#include "firmware/model/arm_model.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <map>
#include <string>
#include <vector>

namespace antsm::sil::detail {

inline constexpr Range kAnyReal{-1e9, 1e9};

ControllerSpec read_controller(TableReader r);
// Keys shared by [controller] and [teleop]: alpha (or alpha_h), kappa with [.gain], switching
// with delta.
int read_alpha(TableReader& r);
control::SwitchingGain read_gain(TableReader& r);
control::Switching read_switching(TableReader& r);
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

}  // namespace antsm::sil::detail
