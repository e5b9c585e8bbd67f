// A chapter-6 teleoperation run ([teleop]): a master and a slave Phantom Omni, each a
// simulated arm (sil/sim/sim_arm.hpp) whose arm controller runs the firmware's master or
// slave role (teleop_sites.hpp), coupled by two delayed channels, T1 master to slave and T2
// slave to master, both drawn from [network.delay] and [network.loss], carrying the encoded
// TeleopMasterMessage and TeleopSlaveMessage packets.
//
// One control period k, t_k = k T:
//   1. both channels deliver the packets due by t_k to the roles' inboxes;
//   2. the master's controller takes the operator's force f_h(t_k) and runs its role; the
//      slave's takes its force sensor's f_e and runs its role;
//   3. on packet periods both publish their packet at t_k;
//   4. the metrics are accumulated and, on record periods, the time series recorded;
//   5. both plants integrate over [t_k, t_k + T], the master pushed by f_h(t_k), the slave by
//      the environment of its [arm.environment].
// Results: the master and the slave as agents (error: ||x_m - x_r|| and ||x_s - x_m||), the
// two links, and TeleopResult (Table 6.2, Fig. 6.7, (6.21)).
// Time series: t; <m>_x.. (master), <m>_r_x.. (reference), <s>_x.., <s>_e_x.. (x_s - x_m);
// per side _tau1..3, _s_norm, _theta; <s>_Bsd, <s>_Ba; fe_x.., fhat_x.., fh_x..; T1_age_ms,
// T2_age_ms.
#pragma once

#include "firmware/model/phantom_omni.hpp"
#include "sil/kinds/link_auth.hpp"
#include "sil/kinds/teleop/teleop_sites.hpp"
#include "sil/net/agent_wire.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/sim_arm.hpp"

#include <memory>
#include <vector>

namespace antsm::sil {

class TeleopRun final : public Run {
 public:
  TeleopRun(const Scenario& sc, const BusTapFactory& taps);

  std::vector<std::string> columns() const override;
  void control(const PeriodTick& tick, std::span<double> row) override;
  void advance(const PeriodTick& tick) override;
  void finish(const CsvTable& table, RunResult& result) override;

 private:
  // The metrics window and the run-long maxima.
  struct Window {
    std::vector<double> error_components;   // x_s - x_m, pooled over x, y, z
    std::vector<double> master_components;  // x_m - x_r
    std::vector<double> error_norms;
    std::vector<double> master_norms;
    std::vector<double> force_errors;
    Vec3 motion_sum = Vec3::Zero();  // x_m
    Vec3 motion_sq = Vec3::Zero();
    Vec3 error_sum = Vec3::Zero();
    Vec3 error_sq = Vec3::Zero();
    std::size_t samples = 0;
    double saturated_master = 0.0;
    double saturated_slave = 0.0;
    std::uint64_t rejected_master = 0;
    std::uint64_t rejected_slave = 0;
    Vec3 max_tau_master = Vec3::Zero();
    Vec3 max_tau_slave = Vec3::Zero();
    double max_age_t1 = 0.0;
    double max_age_t2 = 0.0;
    double b_sd_max = 0.0;
    double b_a_max = 0.0;
    bool master_diverged = false;
    bool slave_diverged = false;
  };

  void record(std::span<double> row) const;
  void accumulate();

  const Scenario& sc_;
  const TeleopSpec& spec_;
  const ArmSpec& master_spec_;
  const ArmSpec& slave_spec_;
  SimArm<model::PhantomOmni> master_arm_;
  SimArm<model::PhantomOmni> slave_arm_;
  TeleopMasterSite master_;
  TeleopSlaveSite slave_;
  Channel<WireBytes> to_slave_;   // T1
  Channel<WireBytes> to_master_;  // T2
  protocol::AgentOutbox master_out_{kTeleopMasterAgent};
  protocol::AgentOutbox slave_out_{kTeleopSlaveAgent};
  std::vector<Expression> human_;
  RunAuth auth_;
  protocol::OutLink master_to_slave_{};
  protocol::OutLink slave_to_master_{};
  SilenceLog slave_hears_master_{};
  SilenceLog master_hears_slave_{};
  Vec3 f_h_ = Vec3::Zero();
  TimeNs now_ = 0;
  Window window_;
};

}  // namespace antsm::sil
