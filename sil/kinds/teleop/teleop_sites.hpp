// The two sites of a chapter-6 teleoperation run as the scenario chooses them at run time
// ([teleop] scheme): the firmware's master and slave roles (firmware/node/roles/teleop_*) with
// the scheme's laws, behind one type per site so the run never branches on the scheme. The
// dispatch is a variant; a target image instantiates one role with its one law instead.
#pragma once

#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/roles/teleop_master_role.hpp"
#include "firmware/node/roles/teleop_slave_role.hpp"
#include "sil/scenario/scenario.hpp"

#include <span>
#include <variant>

namespace antsm::sil {

// The laws' model of an Omni: Table 3.3 scaled by (1 - the arm's uncertainty fractions).
using TeleopNominal = model::ScaledArm<model::PhantomOmni>;

// The agent indices of the two sites (their packets' sender fields).
inline constexpr std::uint8_t kTeleopMasterAgent = 1;
inline constexpr std::uint8_t kTeleopSlaveAgent = 2;

TeleopNominal teleop_nominal(const ArmSpec& arm);

class TeleopMasterSite {
 public:
  // f_h0: the operator's force at t = 0 (for teleop.impedance.balance_initial_force).
  TeleopMasterSite(const Scenario& sc, const ArmSpec& arm, const Vec3& f_h0);

  Vec3 step(const node::JointSample<3>& s) {
    return std::visit([&](auto& r) -> Vec3 { return r.step(s); }, role_);
  }
  void set_operator_force(const Vec3& f_h) {
    std::visit([&](auto& r) { r.set_operator_force(f_h); }, role_);
  }
  protocol::AgentInbox<protocol::TeleopSlaveMessage>& inbox() {
    return std::visit(
        [](auto& r) -> auto& { return r.inbox(); }, role_);
  }
  const protocol::AgentInbox<protocol::TeleopSlaveMessage>& inbox() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.inbox(); }, role_);
  }
  const protocol::TeleopMasterMessage& message() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.message(); }, role_);
  }
  const node::TeleopStep& last() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.last(); }, role_);
  }
  bool has_reference() const {
    return std::visit([](const auto& r) { return r.has_reference(); }, role_);
  }
  const control::teleop::TaskReference<3>& reference() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.reference(); }, role_);
  }
  const Vec3& force_used() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.force_used(); }, role_);
  }
  bool force_valid() const {
    return std::visit([](const auto& r) { return r.force_valid(); }, role_);
  }

 private:
  using Ntsm = control::teleop::MasterAdaptiveNtsm<TeleopNominal>;
  using PLike = control::teleop::PLike<TeleopNominal>;
  using Role = std::variant<node::TeleopMasterRole<TeleopNominal, Ntsm>,
                            node::TeleopMasterRole<TeleopNominal, PLike>>;
  static Role make(const Scenario& sc, const ArmSpec& arm, const Vec3& f_h0);

  Role role_;
};

class TeleopSlaveSite {
 public:
  TeleopSlaveSite(const Scenario& sc, const ArmSpec& arm);

  Vec3 step(const node::JointSample<3>& s) {
    return std::visit([&](auto& r) -> Vec3 { return r.step(s); }, role_);
  }
  void set_environment_force(const Vec3& f_e) {
    std::visit([&](auto& r) { r.set_environment_force(f_e); }, role_);
  }
  protocol::AgentInbox<protocol::TeleopMasterMessage>& inbox() {
    return std::visit(
        [](auto& r) -> auto& { return r.inbox(); }, role_);
  }
  const protocol::AgentInbox<protocol::TeleopMasterMessage>& inbox() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.inbox(); }, role_);
  }
  const protocol::TeleopSlaveMessage& message() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.message(); }, role_);
  }
  const node::TeleopStep& last() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.last(); }, role_);
  }
  const control::teleop::SlaveBounds& bounds() const {
    return std::visit(
        [](const auto& r) -> const auto& { return r.bounds(); }, role_);
  }

 private:
  using Antsm = control::teleop::SlaveAdaptiveNtsm<TeleopNominal>;
  using Ntsm = control::teleop::NtsmNoSelfDelay<TeleopNominal>;
  using PLike = control::teleop::PLike<TeleopNominal>;
  using Role = std::variant<node::TeleopSlaveRole<TeleopNominal, Antsm>,
                            node::TeleopSlaveRole<TeleopNominal, Ntsm>,
                            node::TeleopSlaveRole<TeleopNominal, PLike>>;
  static Role make(const Scenario& sc, const ArmSpec& arm);

  Role role_;
};

}  // namespace antsm::sil
