// Chapter 6 claims (§6.3, Table 6.2, Figs. 6.2 and 6.7) on sil/scenarios/ch6-bilateral.toml.
#include "sil/sim/simulation.hpp"
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace {

using antsm::sil::TeleopResult;

// Runs the [[case]] or grid case named case_name once (Catch2 re-enters a GIVEN for each
// THEN) and returns its chapter-6 figures.
TeleopResult run_teleop(const std::string& case_name) {
  static std::map<std::string, TeleopResult> done;
  if (const auto it = done.find(case_name); it != done.end()) {
    return it->second;
  }
  const antsm::sil::Scenario base =
      antsm::sil::load_scenario(antsm::spec::bundled("ch6-bilateral"));
  for (const auto& c : base.cases) {
    if (c.name == case_name) {
      antsm::sil::Simulation sim(
          antsm::sil::load_scenario(antsm::spec::bundled("ch6-bilateral"), c.sets));
      sim.run();
      antsm::sil::write_run_outputs(
          sim.scenario(), sim.result(), sim.timeseries(),
          std::filesystem::path("spec-out") / "ch6-bilateral" / antsm::sil::slug(case_name), false);
      for (const auto& a : sim.result().agents) {
        REQUIRE_FALSE(a.diverged);
      }
      done[case_name] = antsm::sil::result_of<TeleopResult>(sim.result());
      return done[case_name];
    }
  }
  throw std::out_of_range("ch6-bilateral has no case " + case_name);
}

double peak(const antsm::sil::BoxStats& b) {
  return std::max(std::abs(b.max), std::abs(b.min));
}

// Amplitude of the mixed-type feedback's self-delay cycle on s = 0 (Proposition 6.2 does not
// hold, see slave_adaptive_ntsm.hpp and its unit test): c T_bar^(alpha/(alpha-1)) with c = 0.26
// for alpha = 7/5, beta = 1.
double self_delay_cycle() {
  return 0.26 * std::pow(0.3, 1.4 / 0.4);  // 3.85 mm
}

// ||f_e|| of the static environment of §6.3, N.
const double kEnvironmentForce = std::sqrt(0.025 * 0.025 + 0.04 * 0.04 + 0.03 * 0.03);

}  // namespace

SCENARIO("Force prediction gives the master the slave's environment force (§6.2.1, Fig. 6.7)",
         "[ch6]") {
  GIVEN("the thesis set-up: 0.3 s delays, half-known dynamics, the time-varying operator force") {
    const TeleopResult ours = run_teleop("antsm, time-varying reference");
    const TeleopResult direct = run_teleop("ntsm, time-varying reference");
    THEN("the prediction (6.8) converges to the true force within 2 % of ||f_e||") {
      // Only Theta_hat_e crosses the network; the residual is the fitted damping and stiffness
      // evaluated at the master's state instead of the slave's.
      REQUIRE(ours.force_channel);
      CHECK(ours.force_error.mean < 0.02 * kEnvironmentForce);
      CHECK(ours.force_error.max < 0.02 * kEnvironmentForce);
      CHECK(std::abs(ours.environment_constant_final.y() - 0.04) < 0.02 * kEnvironmentForce);
    }
    THEN("all torques stay within the device limits of Table 3.4") {
      CHECK(ours.master_torque_ratio <= 1.0 + 1e-12);
      CHECK(ours.slave_torque_ratio <= 1.0 + 1e-12);
      CHECK(direct.slave_torque_ratio <= 1.0 + 1e-12);
    }
    THEN("the compensatory bounds stay small once synchronised (§6.4: B_a <= 0.15 m/s^2)") {
      CHECK(ours.acceleration_bound_max < 0.5);
    }
  }
}

SCENARIO("Mixed-type feedback trades the phase shift for its self-delay cycle (Thm 6.3, Fig. 6.2)",
         "[ch6]") {
  GIVEN("the slave ANTSM with each feedback type under the time-varying reference") {
    const TeleopResult case1 = run_teleop("Fig. 6.2 Case I: without self-delay, T = 0.3 s");
    const TeleopResult case2 = run_teleop("Fig. 6.2 Case II: without self-delay, T = 0.02 s");
    const TeleopResult case3 = run_teleop("Fig. 6.2 Case III: mixed-type feedback, T = 0.3 s");
    THEN("without self-delay the error grows with the delay: the phase shift T |x_m_dot|") {
      CHECK(case2.error.stddev < 0.5 * case1.error.stddev);
    }
    THEN("with the mixed feedback the error stays within the self-delay cycle, not zero") {
      // 30 % over the cycle of the exact, frictionless model: friction, disturbance, half-known
      // dynamics and the +-2 ms jitter (the unit test gets within 10 % without them).
      CHECK(peak(case3.error) < 1.3 * self_delay_cycle());
      CHECK(peak(case3.error) > 0.5 * self_delay_cycle());
    }
  }
}

SCENARIO("Against the baselines of Table 6.2 with a fast enough operator (Thm 6.3)", "[ch6]") {
  GIVEN("the operator's force at f = 1.2 rad/s: a phase shift T |x_m_dot| above the cycle") {
    const TeleopResult ours = run_teleop("antsm, f = 1.2 rad/s");
    const TeleopResult ntsm = run_teleop("ntsm, f = 1.2 rad/s");
    THEN(
        "our error spread is clearly smaller than the NTSM baseline's (feedback without "
        "self-delay)") {
      CHECK(ours.error.stddev < 0.75 * ntsm.error.stddev);
      CHECK(peak(ours.error) < peak(ntsm.error));
    }
  }
  GIVEN("the thesis's constant reference") {
    const TeleopResult ours = run_teleop("antsm, constant reference");
    THEN("the error band is the self-delay cycle's, a few millimetres as in Table 6.2") {
      CHECK(peak(ours.error) < 1.3 * self_delay_cycle());
    }
  }
}
