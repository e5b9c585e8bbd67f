// The time series of a consensus run: t_s, the leader's position L_x L_y L_z, then per
// follower <name>_q1.., _x _y _z, _e (||p_i - p_0||), _eo (orientation error), _tau1..,
// with NTSM _s _kappa, adaptive _theta _Bsd _Bae _Btv, energy _varpi _E, estimator _R<k>
// _R<k>_ref _Vq<k> _qd_err _qm<k> _qhat<k>; then per link <from>_to_<to>_age_ms, _lost and,
// with selection, _omega.
#include "firmware/math/quaternion.hpp"
#include "sil/kinds/consensus/consensus_run.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace antsm::sil {

// The §4.3 columns of one agent (name prefix p, n joints).
void ConsensusRun::add_estimation_columns(std::vector<std::string>& cols, const std::string& p,
                                          int n) const {
  if (energy_) {
    cols.push_back(p + "varpi");
    cols.push_back(p + "E");
  }
  if (!estimating_) {
    return;
  }
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "R" + std::to_string(k));
    cols.push_back(p + "R" + std::to_string(k) + "_ref");
  }
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "Vq" + std::to_string(k));
  }
  cols.push_back(p + "qd_err");
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "qm" + std::to_string(k));
    cols.push_back(p + "qhat" + std::to_string(k));
  }
}

// The §4.3 values of agent i, in the order of add_estimation_columns().
void ConsensusRun::record_estimation(std::size_t i, std::span<double> row, std::size_t& c) const {
  const ConsensusAgentBase& a = *agents_[i];
  const node::ConsensusDiagnostics<3>& d = a.diagnostics();
  if (energy_) {
    row[c++] = d.energy_index;
    row[c++] = d.stored_energy;
  }
  if (!estimating_) {
    return;
  }
  const Vec3 r = a.measurement_variance();
  for (int k = 0; k < a.dof(); ++k) {
    const double sd = sc_.arms[i].noise_std[static_cast<std::size_t>(k)];
    row[c++] = r(k);
    row[c++] = sd * sd;
  }
  const Vec3 v = a.position_intensity();
  for (int k = 0; k < a.dof(); ++k) {
    row[c++] = v(k);
  }
  row[c++] = a.velocity_error().norm();
  for (int k = 0; k < a.dof(); ++k) {
    row[c++] = d.measured_q(k);
    row[c++] = d.estimated_q(k);
  }
}

std::vector<std::string> ConsensusRun::columns() const {
  std::vector<std::string> cols{"t_s", "L_x", "L_y", "L_z"};
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const std::string p = sc_.arms[i].name + "_";
    const int n = agents_[i]->dof();
    for (int k = 1; k <= n; ++k) {
      cols.push_back(p + "q" + std::to_string(k));
    }
    for (const char* c : {"x", "y", "z"}) {
      cols.push_back(p + c);
    }
    cols.push_back(p + "e");
    cols.push_back(p + "eo");
    for (int k = 1; k <= n; ++k) {
      cols.push_back(p + "tau" + std::to_string(k));
    }
    if (sliding_mode_) {
      cols.push_back(p + "s");
      cols.push_back(p + "kappa");
    }
    if (adaptive_) {
      for (const char* c : {"theta", "Bsd", "Bae", "Btv"}) {
        cols.push_back(p + c);
      }
    }
    add_estimation_columns(cols, p, n);
  }
  for (const auto& l : links_) {
    const std::string name =
        (l->from < 0 ? std::string("L") : sc_.arms[static_cast<std::size_t>(l->from)].name) +
        "_to_" + sc_.arms[static_cast<std::size_t>(l->to)].name;
    cols.push_back(name + "_age_ms");
    cols.push_back(name + "_lost");
    if (selecting_ && l->from >= 0) {
      cols.push_back(name + "_omega");
    }
  }
  return cols;
}

void ConsensusRun::record(std::span<double> row) const {
  std::size_t c = 0;
  row[c++] = to_seconds(now_);
  const control::AgentState& l = leader_state_;
  for (int k = 0; k < 3; ++k) {
    row[c++] = l.pose(k);
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const ConsensusAgentBase& a = *agents_[i];
    const Vec3 q = a.joint_angles();
    for (int k = 0; k < a.dof(); ++k) {
      row[c++] = q(k);
    }
    const Vec3 p = a.true_position();
    for (int k = 0; k < 3; ++k) {
      row[c++] = p(k);
    }
    row[c++] = (p - l.position()).norm();
    row[c++] = orientation_error(a.true_orientation(), l.orientation());
    const Vec3 tau = a.applied_torque();
    for (int k = 0; k < a.dof(); ++k) {
      row[c++] = tau(k);
    }
    const node::LawOutput<3>& d = a.law();
    if (sliding_mode_) {
      row[c++] = d.s_norm;
      row[c++] = d.kappa;
    }
    if (adaptive_) {
      row[c++] = d.theta_hat;
      row[c++] = d.bounds.self_delay;
      row[c++] = d.bounds.acceleration_error;
      row[c++] = d.bounds.time_varying;
    }
    record_estimation(i, row, c);
  }
  for (const auto& lk : links_) {
    const auto& inbox = agents_[static_cast<std::size_t>(lk->to)]->inbox(lk->inbox);
    row[c++] = inbox.has_value() ? 1e3 * to_seconds(inbox.age(now_)) : std::nan("");
    row[c++] = lk->last_lost ? 1.0 : 0.0;
    if (selecting_ && lk->from >= 0) {
      row[c++] = agents_[static_cast<std::size_t>(lk->to)]
                     ->diagnostics()
                     .omega[static_cast<std::size_t>(lk->ordinal)];
    }
  }
  if (c != row.size()) {
    throw std::logic_error("time-series row filled with " + std::to_string(c) + " of " +
                           std::to_string(row.size()) + " values");
  }
}

}  // namespace antsm::sil
