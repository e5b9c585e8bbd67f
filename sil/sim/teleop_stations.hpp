// The two sites of a chapter-6 teleoperation run (teleop_simulation.hpp): each a simulated
// Phantom Omni (plant, joint sensor, disturbance) with its side's firmware laws.
//   master: the operator's force f_h moves the impedance reference (6.9), which the master
//           law tracks ((6.10)-(6.12) ours; the same law without adaptation for the NTSM
//           baseline); the force fed to (6.9) is the prediction (6.8) from the slave's
//           parameters (ours) or the delayed measured force (NTSM, "direct transmission").
//   slave:  the slave law follows the delayed master state ((6.13)-(6.19) ours, the NTSM of
//           [108] without self-delay), measures the environment force and, for ours,
//           estimates the environment parameters (6.5)-(6.6) it sends instead of the force.
//   P-like: both sides run the joint-space law of [88] on each other's delayed joint angles.
// Only what the packets below carry crosses the network.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/control/teleop/force_predictor.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"
#include "firmware/control/teleop/ntsm_no_self_delay.hpp"
#include "firmware/control/teleop/p_like.hpp"
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "sil/net/channel.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"
#include "sil/scenario/scenario.hpp"

#include <optional>
#include <variant>
#include <vector>

namespace antsm::sil {

// Master to slave: the master's task-space state with its acceleration estimate (5.8), and
// its joint angles (the P-like law's only signal).
struct MasterPacket {
  control::AgentState state{};
  Vec3 q = Vec3::Zero();
};

// Slave to master: Theta_hat_e with the regressor's states (ours), the measured force (the
// NTSM baseline's direct transmission) and the joint angles (P-like).
struct SlavePacket {
  control::teleop::EnvironmentPacket<3> environment{};
  Vec3 f_e = Vec3::Zero();
  Vec3 q = Vec3::Zero();
};

// The laws' model of an Omni: Table 3.3 scaled by (1 - the arm's uncertainty fractions).
using TeleopNominal = model::ScaledArm<model::PhantomOmni>;

// One simulated Omni: plant (Table 3.3, the device itself), sensor, disturbance and the
// velocity the laws see.
class TeleopArm {
 public:
  TeleopArm(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed);

  // Measured joint angles and velocity at t (the velocity measured or differentiated).
  void measure(double t_s, Vec3& q, Vec3& qd);
  // Holds tau over [t, t + dt] with the external force f_ext on the end effector.
  bool advance(double t_s, double dt_s, const Vec3& tau, const Vec3& f_ext);

  const TeleopNominal& nominal() const { return nominal_; }
  Vec3 true_position() const;
  Vec3 environment_force() const { return plant_.environment_force_now(); }
  Vec3 q() const { return plant_.q(); }
  const Vec3& applied_torque() const { return plant_.applied_torque(); }
  bool diverged() const { return plant_.diverged(); }

 private:
  TeleopNominal nominal_;
  ArmPlant<model::PhantomOmni> plant_;
  JointSensor<3> sensor_;
  Disturbance<3> disturbance_;
  std::optional<math::FilteredDifferentiator<double, 3>> differentiator_;
};

// What a side's law did this period, for the time series and the metrics.
struct SideStep {
  Vec3 tau = Vec3::Zero();
  Vec3 s = Vec3::Zero();
  double theta_hat = 0.0;
  double kappa = 0.0;
  bool saturated = false;
  bool rejected = false;
};

class MasterStation {
 public:
  // f_h0: the operator's force at t = 0 (for teleop.impedance.balance_initial_force).
  MasterStation(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, const Vec3& f_h0);

  // One control period at now with the operator's force and the newest slave packet held.
  void control(TimeNs now, const Vec3& f_h, const HoldLastReceiver<SlavePacket>& from_slave);
  MasterPacket packet() const { return packet_; }

  TeleopArm& arm() { return arm_; }
  const TeleopArm& arm() const { return arm_; }
  const SideStep& last() const { return last_; }
  const control::teleop::TaskReference<3>& reference() const { return reference_; }
  bool has_reference() const { return impedance_.has_value(); }
  // The environment force this side feeds (6.9): predicted (ours), delayed measured (NTSM).
  const Vec3& force_used() const { return force_used_; }
  bool force_valid() const { return force_valid_; }

 private:
  using Ntsm = control::teleop::MasterAdaptiveNtsm<TeleopNominal>;
  using PLike = control::teleop::PLike<TeleopNominal>;

  void force_feedback(TimeNs now, const Vec3& x, const Vec3& xd,
                      const HoldLastReceiver<SlavePacket>& from_slave);

  TeleopScheme scheme_;
  TeleopArm arm_;
  std::variant<Ntsm, PLike> law_;
  std::optional<control::teleop::ImpedanceReference<3>> impedance_;
  control::teleop::ForcePredictor<3> predictor_;
  control::teleop::TaskReference<3> reference_{};
  MasterPacket packet_{};
  SideStep last_{};
  Vec3 force_used_ = Vec3::Zero();
  bool force_valid_ = false;
};

class SlaveStation {
 public:
  SlaveStation(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed);

  void control(TimeNs now, const HoldLastReceiver<MasterPacket>& from_master);
  SlavePacket packet() const { return packet_; }

  TeleopArm& arm() { return arm_; }
  const TeleopArm& arm() const { return arm_; }
  const SideStep& last() const { return last_; }
  const control::teleop::SlaveBounds& bounds() const { return bounds_; }
  const Vec3& measured_force() const { return f_e_; }

 private:
  using Antsm = control::teleop::SlaveAdaptiveNtsm<TeleopNominal>;
  using Ntsm = control::teleop::NtsmNoSelfDelay<TeleopNominal>;
  using PLike = control::teleop::PLike<TeleopNominal>;

  template <typename Law>
  void run_sliding(Law& law, TimeNs now, const Vec3& q, const Vec3& qd,
                   const HoldLastReceiver<MasterPacket>& from_master);

  TeleopScheme scheme_;
  TeleopArm arm_;
  std::variant<Antsm, Ntsm, PLike> law_;
  std::optional<control::teleop::ForceEstimator<3>> estimator_;
  control::teleop::SlaveBounds bounds_{};
  SlavePacket packet_{};
  SideStep last_{};
  Vec3 f_e_ = Vec3::Zero();
};

}  // namespace antsm::sil
