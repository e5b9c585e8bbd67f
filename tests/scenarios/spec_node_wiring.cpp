// The bundled Omni scenarios run their controllers inside the CAN nodes (scenario.wiring =
// "nodes", the default). This spec runs representative cases with the nodes and with a
// direct call of the law and asserts that the bus changes the figures by no more than what
// it physically adds: about 0.45 ms from the sample to the torque (SYNC, three feedback PDOs,
// the command PDO at 1 Mbit/s), angles in encoder increments, velocities in 1 mrad/s units
// and torques in per mille of the rated torque. (The chapter-4/5 2-link examples run at
// 5 kHz, which no classic CAN bus carries; they call the laws directly, see their files.)
// Chapters 6 and 7 run every arm (master, slave; master, leader, follower) behind its own
// bus, with the firmware's roles in the arm controllers and the encoded packets between them.
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using antsm::sil::result_of;
using antsm::sil::SmmsResult;
using antsm::sil::TeleopResult;
using antsm::spec::run_case;

namespace {

struct WiringCase {
  std::string scenario;
  std::string case_name;  // empty: the scenario as written
  std::vector<std::string> sets;
};

std::unique_ptr<antsm::sil::Simulation> run_wired(const WiringCase& w, const char* wiring) {
  std::vector<std::string> sets = w.sets;
  sets.push_back(std::string("scenario.wiring=") + wiring);
  if (w.case_name.empty()) {
    auto sim = std::make_unique<antsm::sil::Simulation>(
        antsm::sil::load_scenario(antsm::spec::bundled(w.scenario), sets));
    sim->run();
    return sim;
  }
  return run_case(w.scenario, w.case_name, sets);
}

// Within rel of the direct call's value, or within abs of it for values near zero.
bool close(double nodes, double direct, double rel, double abs) {
  return std::abs(nodes - direct) <= std::max(rel * std::abs(direct), abs);
}

void check_buses(const antsm::sil::Simulation& sim) {
  for (const auto& a : sim.result().agents) {
    REQUIRE(a.bus.has_value());
    CHECK(a.bus->fault == antsm::node::ArmFault::kNone);
    CHECK(a.bus->stale_steps == 0);
    CHECK(a.bus->overruns == 0);
    CHECK(a.bus->tx_failures == 0);
    CHECK(a.bus->rx_overruns == 0);
    CHECK(a.bus->watchdog_expiries == 0);
    CHECK(a.bus->load < 0.70);
    CHECK_FALSE(a.diverged);
  }
  for (const auto& l : sim.result().links) {
    CHECK(l.rejected == 0);
  }
}

}  // namespace

SCENARIO("The controllers give the same results inside the CAN nodes as by direct calls",
         "[nodes]") {
  const std::vector<WiringCase> cases = {
      {"omni-network-pd", "", {}},
      {"ch4-omni-pair", "velocity filter tau = 0.02 s", {}},
      {"ch4-omni-pair", "G(s) with tau = 0.09 s in the loop", {}},
      {"ch4-omni-pair", "ideal velocity measurement", {}},
      {"ch5-logistic-gain", "Fig. 5.2: logistic kappa0 = 1.8, L1 = 5, L2 = 17", {}},
      {"ch4-neighbour-selection", "Case 2: single arms, filter in the loop", {}},
      {"ch4-neighbour-selection", "Case 3: network, no selection", {}},
  };
  for (const auto& w : cases) {
    GIVEN(w.scenario + ": " + w.case_name) {
      const auto nodes = run_wired(w, "nodes");
      const auto direct = run_wired(w, "direct");
      THEN("no arm controller faulted, every period had all its feedback, nothing was lost") {
        for (const auto& a : nodes->result().agents) {
          REQUIRE(a.bus.has_value());
          CHECK(a.bus->fault == antsm::node::ArmFault::kNone);
          CHECK(a.bus->stale_steps == 0);
          CHECK(a.bus->overruns == 0);
          CHECK(a.bus->tx_failures == 0);
          CHECK(a.bus->rx_overruns == 0);
          CHECK(a.bus->watchdog_expiries == 0);
          CHECK(a.bus->load < 0.70);  // the budget for 3 joints at 1 kHz
        }
      }
      THEN("each follower's mean tracking error is within 10 % (or 20 um) of the direct call's") {
        // Tolerance: measured differences are 0.1 % (noisy UKF cases: the law reads the same
        // noise samples in both wirings), about 1 % (Omni pair, PD network, logistic gain) and
        // up to 8 % where the 0.09 s differentiator already makes the loop slow (the bus
        // latency adds to its lag); 10 % is below every effect the specs assert.
        for (std::size_t i = 0; i < nodes->result().agents.size(); ++i) {
          const auto& n = nodes->result().agents[i];
          const auto& d = direct->result().agents[i];
          INFO(n.name << ": nodes " << n.error.mean << " m, direct " << d.error.mean << " m");
          CHECK(std::abs(n.error.mean - d.error.mean) <= std::max(0.10 * d.error.mean, 20e-6));
          CHECK_FALSE(n.diverged);
        }
      }
    }
  }
}

SCENARIO("Teleoperation gives the same Table 6.2 figures inside the CAN nodes (§6.3)", "[nodes]") {
  // Measured (40 s runs, window [20, 40] s): the spread and peaks of x_s - x_m move by at most
  // 2.3 % between the wirings and the force error by less than 0.1 %; the one larger relative
  // change is the NTSM baseline's maximum under the constant reference, 3.8e-5 against
  // 4.6e-5 m: a value near zero, 8 um apart, within the 20 um floor below.
  for (const char* c : {"antsm, time-varying reference", "ntsm, constant reference",
                        "p_like, time-varying reference"}) {
    GIVEN(std::string("ch6-bilateral: ") + c) {
      const auto nodes = run_wired({"ch6-bilateral", c, {}}, "nodes");
      const auto direct = run_wired({"ch6-bilateral", c, {}}, "direct");
      THEN("both arm controllers ran every period on fresh feedback; every packet decoded") {
        check_buses(*nodes);
      }
      THEN("the Table 6.2 statistics are within 10 % (or 20 um) of the direct call's") {
        const auto& n = result_of<TeleopResult>(nodes->result());
        const auto& d = result_of<TeleopResult>(direct->result());
        INFO("SD " << n.error.stddev << " / " << d.error.stddev << ", max " << n.error.max << " / "
                   << d.error.max << ", min " << n.error.min << " / " << d.error.min);
        CHECK(close(n.error.stddev, d.error.stddev, 0.10, 20e-6));
        CHECK(close(n.error.mean, d.error.mean, 0.10, 20e-6));
        CHECK(close(n.error.max, d.error.max, 0.10, 20e-6));
        CHECK(close(n.error.min, d.error.min, 0.10, 20e-6));
        if (d.force_channel) {
          CHECK(close(n.force_error.mean, d.force_error.mean, 0.10, 1e-6));
        }
      }
    }
  }
}

SCENARIO("Cooperative manipulation gives the same §7.3 figures inside the CAN nodes", "[nodes]") {
  // Measured (30 s runs, window [10, 30] s): the allocation is identical to 0.01 %, the
  // master's and the object's tracking spread within 0.6 %, the mean internal force within
  // 10 % (its window maximum, a single peak of the chattering grasp force, moves by up to
  // 13 %: not asserted), the prediction error within 7.1 %.
  GIVEN("ch7-smms: Case 1") {
    const char* c = "Case 1: zeta = lambda = 0.5";
    const auto nodes = run_wired({"ch7-smms", c, {}}, "nodes");
    const auto direct = run_wired({"ch7-smms", c, {}}, "direct");
    THEN("the three arm controllers ran every period on fresh feedback; every packet decoded") {
      check_buses(*nodes);
    }
    THEN("allocation, tracking, internal force and prediction are within 10 %") {
      const auto& n = result_of<SmmsResult>(nodes->result());
      const auto& d = result_of<SmmsResult>(direct->result());
      CHECK(close(n.leader_wrench_mean.z(), d.leader_wrench_mean.z(), 0.01, 0.0));
      CHECK(close(n.follower_wrench_mean.z(), d.follower_wrench_mean.z(), 0.01, 0.0));
      CHECK(close(n.master_position_error.stddev, d.master_position_error.stddev, 0.10, 0.0));
      CHECK(close(n.object_position_error.stddev, d.object_position_error.stddev, 0.10, 0.0));
      CHECK(close(n.internal_force.mean, d.internal_force.mean, 0.10, 0.0));
      CHECK(close(n.force_prediction_error.mean, d.force_prediction_error.mean, 0.10, 0.0));
    }
  }
}
