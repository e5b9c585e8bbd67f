// A chapter-7 single-master-multiple-slave run ([smms]): a master Phantom Omni moved by the
// operator and two cooperating Omni slaves, a leader and a follower, holding one object; each
// a simulated arm (sil/sim/sim_arm.hpp) whose arm controller runs the firmware's role
// (smms_setup.hpp). Three delayed channels carry the encoded packets: T_m0 master to leader
// (SmmsMotionMessage) and T_0m leader to master (SmmsWrenchMessage) from [network.delay], T_i0
// leader to follower (SmmsForwardMessage) from [smms.cooperation_delay].
//
// One control period k, t_k = k T:
//   1. the channels deliver the packets due by t_k to the roles' inboxes;
//   2. the object's load is shared out (the leader's grasp pose (7.20)-(7.21), (7.13), the
//      allocation); the master's controller takes the operator's wrench h_h(t_k) and q_d(t_k)
//      and runs its role; the leader's takes its wrist sensor's wrench and runs its role; the
//      follower's runs its role;
//   3. on packet periods the master and the leader publish at t_k;
//   4. the metrics are accumulated and, on record periods, the time series recorded;
//   5. the plants integrate over [t_k, t_k + T] with the torques held: the master pushed by
//      the operator, each slave carrying its share of the object as a payload inside its
//      integrator and its torque share as an external torque.
// Time series columns (role prefixes m_ master, l_ leader, f_ follower, obj_ object):
//   t; m_x m_y m_z, m_r_x m_r_y m_r_z (reference (7.3)), m_ea_x m_ea_y m_ea_z (e^a of the
//   master against x_r); obj_x obj_y obj_z (object from the leader's grasp), obj_ea_x..z (e^a of
//   the object against its desired pose, the delayed master's); l_x l_y l_z, f_x f_y f_z (end
//   effectors, world); hO_fx hO_fy hO_fz hO_tx hO_ty hO_tz (object wrench (7.15)), hL_* and hF_*
//   (allocated wrenches, same six suffixes), tadd_x..z (Delta x f_O); fint_x..z, tint_x..z
//   (internal wrench at the leader's contact, consistent (7.37)); h0_fx..fz (the force the leader
//   applies), hhat_fx..fz (the master's prediction (7.7)); m_tau1..3, l_tau1..3, f_tau1..3 (N m);
//   m_theta l_theta f_theta (Theta_hat); l_Bsd f_Bsd (B_sd); Tm0_age_ms T0m_age_ms Ti0_age_ms.
// Results: the three arms as agents (error: ||p_m - p_r||, the object's ||p_O - p_O^d||, the
// follower's ||p_1 - p_1^d||), the links, and SmmsResult.
#pragma once

#include "firmware/control/smms/internal_wrench.hpp"
#include "sil/kinds/link_auth.hpp"
#include "sil/kinds/smms/smms_setup.hpp"
#include "sil/kinds/smms/smms_window.hpp"
#include "sil/net/agent_wire.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/sim_arm.hpp"

#include <array>
#include <memory>
#include <vector>

namespace antsm::sil {

class SmmsRun final : public Run {
 public:
  SmmsRun(const Scenario& sc, const BusTapFactory& taps);

  std::vector<std::string> columns() const override;
  void control(const PeriodTick& tick, std::span<double> row) override;
  void advance(const PeriodTick& tick) override;
  void finish(const CsvTable& timeseries, RunResult& result) override;

 private:
  void record(std::span<double> row) const;
  static constexpr int kSlaves = control::smms::kCooperatingSlaves;
  using Arm = SimArm<RatedOmni>;

  void share_load();
  void operator_input(double t);
  void accumulate(bool in_window);
  control::smms::TaskMotion true_motion(const Arm& arm, int base) const;  // base -1: master

  const Scenario& sc_;
  const SmmsSpec& spec_;
  control::smms::Cooperation cooperation_;
  Arm master_arm_;
  Arm leader_arm_;
  Arm follower_arm_;
  SmmsMasterRole master_;
  SmmsLeaderRole leader_;
  SmmsFollowerRole follower_;
  Channel<WireBytes> to_leader_;    // T_m0
  Channel<WireBytes> to_master_;    // T_0m
  Channel<WireBytes> to_follower_;  // T_i0
  protocol::AgentOutbox master_out_{kSmmsMasterAgent};
  protocol::AgentOutbox leader_out_{kSmmsLeaderAgent};
  control::smms::WrenchAllocation<kSlaves> physical_;  // the load sharing of the held object
  std::vector<Expression> human_;
  std::vector<Expression> desired_;
  control::smms::ContactStiffness stiffness_;
  TimeNs now_ = 0;
  Vec6 h_h_ = Vec6::Zero();
  // The object as the leader holds it (7.20)-(7.21), its wrench (7.13) and the slaves' loads.
  control::smms::TaskMotion object_{};
  control::smms::PerArm<Vec6, kSlaves> load_ = control::smms::filled<Vec6, kSlaves>(Vec6::Zero());
  control::smms::InternalWrench<kSlaves> internal_{};
  double squeeze_ = 0.0;
  SmmsWindow window_;
  RunAuth auth_;
  protocol::OutLink master_to_leader_{};
  protocol::OutLink leader_to_master_{};
  protocol::OutLink leader_to_follower_{};
  std::array<SilenceLog, 3> silence_{};  // leader hears master, master leader, follower leader
};

}  // namespace antsm::sil
