// Chapter 7 claims (§7.3, Figs. 7.4-7.13) on sil/scenarios/ch7-smms.toml.
#include "firmware/model/phantom_omni.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace {

using antsm::sil::RunResult;
using antsm::sil::SmmsResult;

// Runs the [[case]] named case_name once (Catch2 re-enters a GIVEN for each THEN).
const RunResult& run_smms(const std::string& case_name) {
  static std::map<std::string, RunResult> done;
  if (const auto it = done.find(case_name); it != done.end()) {
    return it->second;
  }
  const antsm::sil::Scenario base = antsm::sil::load_scenario(antsm::spec::bundled("ch7-smms"));
  for (const auto& c : base.cases) {
    if (c.name == case_name) {
      antsm::sil::Simulation sim(
          antsm::sil::load_scenario(antsm::spec::bundled("ch7-smms"), c.sets));
      sim.run();
      antsm::sil::write_run_outputs(
          sim.scenario(), sim.result(), sim.timeseries(),
          std::filesystem::path("spec-out") / "ch7-smms" / antsm::sil::slug(case_name), false);
      for (const auto& a : sim.result().agents) {
        REQUIRE_FALSE(a.diverged);
        REQUIRE(a.rejected_steps == 0);
      }
      done[case_name] = sim.result();
      return done[case_name];
    }
  }
  throw std::out_of_range("ch7-smms has no case " + case_name);
}

double peak(const antsm::sil::BoxStats& b) {
  return std::max(std::abs(b.max), std::abs(b.min));
}

constexpr double kWeight = 0.45 * 9.81;  // m_O g, N
const char* const kCase1 = "Case 1: zeta = lambda = 0.5";
const char* const kCase2 = "Case 2: zeta = lambda = [0.3, 0.7]";

}  // namespace

SCENARIO("The object's weight is split equally for zeta = lambda = 0.5 (§7.3.2, Figs. 7.11, 7.13)",
         "[ch7]") {
  GIVEN("the thesis set-up, Case 1") {
    const SmmsResult& s = antsm::sil::result_of<SmmsResult>(run_smms(kCase1));
    THEN("the object needs about m_O g along z and each slave holds half (thesis: 2.2 N each)") {
      // The window mean of (7.15) at the delayed master motion: gravity plus small dynamics.
      CHECK(std::abs(s.object_wrench_mean.z() - kWeight) < 0.01 * kWeight);
      CHECK(std::abs(s.leader_wrench_mean.z() - 0.5 * s.object_wrench_mean.z()) < 1e-9);
      CHECK(std::abs(s.follower_wrench_mean.z() - 0.5 * s.object_wrench_mean.z()) < 1e-9);
      CHECK(std::abs(s.leader_wrench_mean.z() - 2.2) < 0.02 * 2.2);
    }
    THEN("Delta = 0: no additional torque and no allocated torque (Fig. 7.13 (a), (c))") {
      CHECK(s.displacement.norm() < 1e-12);
      CHECK(s.additional_torque_mean.norm() < 1e-9);
      CHECK(s.allocated_torque_mean.norm() < 1e-9);
      CHECK(s.resultant_error_max < 1e-9);
    }
  }
}

SCENARIO(
    "An unequal split loads the follower and compensates the additional torque (§7.3.2, "
    "Figs. 7.12-7.13)",
    "[ch7]") {
  GIVEN("Case 2: zeta = lambda = [0.3, 0.7], grasp offsets 0.01 m") {
    const SmmsResult& s = antsm::sil::result_of<SmmsResult>(run_smms(kCase2));
    const double fz = s.object_wrench_mean.z();
    THEN("the leader holds 30 % and the follower 70 % of the z-force") {
      CHECK(std::abs(s.leader_wrench_mean.z() - 0.3 * fz) < 1e-3 * fz);
      CHECK(std::abs(s.follower_wrench_mean.z() - 0.7 * fz) < 1e-3 * fz);
      // Thesis: -1.232 / -2.864 N on the arms, i.e. 30 / 70 % of 4.096 N; ours are of
      // m_O g = 4.41 N (the thesis's total is 7 % below its own m_O g).
      CHECK(std::abs(s.leader_wrench_mean.z() - 1.232) < 0.10 * 1.232);
      CHECK(std::abs(s.follower_wrench_mean.z() - 2.864) < 0.10 * 2.864);
    }
    THEN("the additional torque Delta x f_O is 0.004 m x f_z and the allocation cancels it") {
      CHECK(std::abs(s.displacement.norm() - 0.004) < 1e-9);
      CHECK(std::abs(s.additional_torque_mean.norm() - 0.004 * fz) < 0.02 * 0.004 * fz);
      CHECK(std::abs(s.additional_torque_mean.norm() - 0.016) < 0.15 * 0.016);  // thesis
      CHECK((s.allocated_torque_mean + s.additional_torque_mean).norm() <
            0.01 * s.additional_torque_mean.norm());
      CHECK(s.resultant_error_max < 1e-9);
    }
  }
}

SCENARIO("The internal wrench on the object stays small (§7.3.2, Figs. 7.7-7.8)", "[ch7]") {
  GIVEN("both cases") {
    for (const char* c : {kCase1, kCase2}) {
      const SmmsResult& s = antsm::sil::result_of<SmmsResult>(run_smms(c));
      THEN(std::string(c) + ": (7.37) as printed stays at most 0.02 N (the thesis's figure)") {
        CHECK(s.printed_force_max.maxCoeff() <= 0.02);
      }
      THEN(std::string(c) + ": the consistent internal force stays below 0.3 N") {
        // Not the thesis's 0.02 N: two 3-joint arms cannot keep a rigid grasp while the object
        // turns (mobility 0); the master's +-0.08 rad yaw alone moves the 2 cm grasp pair by
        // about 1.6 mm, 0.12 N at K_f / 2 = 75 N/m (ch7-smms.toml).
        CHECK(s.internal_force_max.maxCoeff() < 0.3);
        CHECK(s.internal_force.mean < 0.15);
      }
      THEN(std::string(c) + ": almost no internal torque") {
        CHECK(s.internal_torque_max.maxCoeff() < 0.05);
        CHECK(s.internal_torque.mean < 0.01);
      }
    }
  }
}

SCENARIO(
    "The master tracks its impedance reference and the slaves the master (§7.3.1-7.3.2, "
    "Figs. 7.5-7.6, 7.9-7.10)",
    "[ch7]") {
  GIVEN("Case 1") {
    const RunResult& r = run_smms(kCase1);
    const SmmsResult& s = antsm::sil::result_of<SmmsResult>(r);
    THEN("the master converges in about 3 s and stays within the thesis's error bounds") {
      CHECK(s.master_convergence_s < 3.5);
      CHECK(peak(s.master_position_error) < 3.179e-3);
      CHECK(peak(s.master_orientation_error) < 4.167e-3);
    }
    THEN("the object converges to the delayed master pose in about 5 s and stays near it") {
      CHECK(s.object_convergence_s < 6.0);
      CHECK(peak(s.object_position_error) < 6e-3);
      CHECK(peak(s.follower_position_error) < 6e-3);
    }
    THEN("the slaves' 1.5 N m drives are rarely at their limit in the steady state") {
      // Measured over [10, 30] s: the leader never, the follower in 1.5 % of the periods
      // through the CAN nodes (0 % with wiring = "direct"): its command reaches the joints
      // about 0.45 ms after the sample, and the six-dimensional law's chatter then touches the
      // limit now and then (tests/scenarios/spec_node_wiring.cpp compares the two wirings).
      CHECK(r.agents[1].saturated_fraction < 0.01);
      CHECK(r.agents[2].saturated_fraction < 0.02);
    }
  }
}

SCENARIO("The master predicts the leader's wrench smoothly (§7.3.1, Fig. 7.4)", "[ch7]") {
  GIVEN("Case 1") {
    const SmmsResult& s = antsm::sil::result_of<SmmsResult>(run_smms(kCase1));
    THEN("the prediction's mean is the measured force's, with a fraction of its spread") {
      CHECK((s.predicted_force_mean - s.measured_force_mean).norm() <
            0.02 * s.measured_force_mean.norm());
      CHECK(s.predicted_force_sd < 0.2 * s.measured_force_sd);
    }
  }
}

SCENARIO("Real Omni drives carry a lighter object (Table 3.4 limits)", "[ch7]") {
  GIVEN("m_O = 0.1 kg and the torque limits of Table 3.4") {
    const RunResult& r = run_smms("Table 3.4 limits, m_O = 0.1 kg");
    const SmmsResult& s = antsm::sil::result_of<SmmsResult>(r);
    THEN("the slaves hold it and follow the master within the same bounds") {
      // Joint 2 then needs about 0.25 of its 0.29 N m on average; the sliding-mode chatter of
      // the six-dimensional laws on three joints reaches the limit in most periods (reported).
      CHECK(s.slave_torque_limit.isApprox(antsm::model::PhantomOmni::limits().torque_max));
      CHECK(s.object_convergence_s < 6.0);
      CHECK(peak(s.object_position_error) < 6e-3);
      CHECK(peak(s.follower_position_error) < 6e-3);
    }
  }
}
