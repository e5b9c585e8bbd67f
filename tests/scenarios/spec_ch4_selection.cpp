// §4.3.5 claims on sil/scenarios/ch4-neighbour-selection.toml: what the CD-UKF, the
// inverse-Wishart noise estimation and the energy-index selection do in the closed loop.
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

using antsm::spec::agent;
using antsm::spec::run_case;

SCENARIO("The CD-UKF learns the encoder noise it is not told (Fig. 4.18(a))", "[ch4][ukf]") {
  GIVEN("four Omnis with encoder variances [0.1257 0.2 0.32] rad^2, filters told 0.01") {
    const auto c2 = run_case("ch4-neighbour-selection", "Case 2: single arms, filter in the loop");
    THEN("every arm's estimated measurement variances end within 5 % of the truth") {
      // 20,000 innovations: a sample variance has a relative spread of sqrt(2/N) = 1 %; the
      // innovation also carries the predicted covariance, which is < 1 % of R here.
      for (const auto& a : c2->result().agents) {
        for (int k = 0; k < 3; ++k) {
          CHECK(a.measurement_variance_estimate(k) ==
                Approx(a.measurement_variance_true(k)).epsilon(0.05));
        }
        CHECK(a.covariance_resets == 0U);
        CHECK_FALSE(a.diverged);
      }
    }
  }
}

SCENARIO("Estimates in the loop cost accuracy, and the network amplifies it (Figs. 4.19-4.20)",
         "[ch4][ukf]") {
  GIVEN("the same arms as single manipulators and as the fully connected network") {
    const auto c1 = run_case("ch4-neighbour-selection", "Case 1: single arms, filter observing");
    const auto c2 = run_case("ch4-neighbour-selection", "Case 2: single arms, filter in the loop");
    const auto c3 = run_case("ch4-neighbour-selection", "Case 3: network, no selection");
    THEN("feeding the estimates back raises agent 3's error over the true-state loop") {
      CHECK(agent(*c2, "F3").error_x.mean > 1.2 * agent(*c1, "F3").error_x.mean);
      CHECK(agent(*c2, "F3").error.mean > 1.2 * agent(*c1, "F3").error.mean);
    }
    THEN("the networked agent 3 (no leader link) tracks worse than the single arm") {
      CHECK(agent(*c3, "F3").error.mean > 1.2 * agent(*c2, "F3").error.mean);
    }
    THEN("the errors stay bounded: centimetres, not the thesis's 0.2 m of Case 3") {
      for (const auto& a : c3->result().agents) {
        CHECK(a.error.max < 0.1);
      }
    }
  }
}

SCENARIO("Agent 3 drops neighbours whose energy index falls below 0.85 (Fig. 4.21)",
         "[ch4][selection]") {
  GIVEN("the network with agent 3 selecting, desired index 0.85") {
    const auto c4 = run_case("ch4-neighbour-selection", "Case 4: network, agent 3 selects");
    THEN("it uses some but not all of its neighbours' information over the window") {
      const auto& f3 = agent(*c4, "F3");
      CHECK(f3.selected_fraction > 0.3);
      CHECK(f3.selected_fraction < 0.95);
      CHECK(agent(*c4, "F1").selected_fraction == 1.0);  // the others do not select
    }
    THEN("the energy indexes lie in [0, 1] and sit mostly above the desired index") {
      for (const auto& a : c4->result().agents) {
        CHECK(a.energy_index.min >= 0.0);
        CHECK(a.energy_index.max <= 1.0);
        CHECK(a.energy_index.median > 0.85);
      }
    }
  }
}
