// Chapter 5 claims (§5.3, §5.4.1) on sil/scenarios/ch5-adaptive.toml and ch5-logistic-gain.toml.
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

using antsm::spec::agent;
using antsm::spec::run_case;

SCENARIO("Adaptive NTSM keeps bounded errors under 50 % model uncertainty (§5.4.1)", "[ch5]") {
  GIVEN("three 2-link followers with half-true models, friction, disturbances, 30 ms delays") {
    const auto sign = run_case("ch5-adaptive", "sign function (Fig. 5.9(a))");
    const auto sat = run_case("ch5-adaptive", "saturation (Fig. 5.9(b))");
    THEN("with the sign function the steady-state error stays below a millimetre") {
      // The thesis's band is [-4.3, 5.5] x 1e-4 m per coordinate.
      CHECK(sign->result().pooled_error.max < 1e-3);
      for (const auto& a : sign->result().agents) {
        CHECK_FALSE(a.diverged);
        CHECK(a.convergence_s < 15.0);  // "about 10 s"
      }
    }
    THEN("the saturation costs about an order of magnitude of accuracy") {
      CHECK(sat->result().pooled_error.mean > 5.0 * sign->result().pooled_error.mean);
      CHECK(sat->result().pooled_error.max < 0.05);
    }
  }
}

SCENARIO("A logistic gain keeps the small-gain start and the large-gain accuracy (§5.3)", "[ch5]") {
  GIVEN("one simulated Omni with stick-slip friction and a 30 mm step") {
    const auto k1 = run_case("ch5-logistic-gain", "kappa = 1.0");
    const auto k10 = run_case("ch5-logistic-gain", "kappa = 10.0");
    const auto logistic =
        run_case("ch5-logistic-gain", "Fig. 5.2: logistic kappa0 = 1.8, L1 = 5, L2 = 17");
    THEN("a small constant gain cannot break the static friction: the error stays large") {
      CHECK(agent(*k1, "F1").error.mean > 0.01);
    }
    THEN("a larger constant gain lowers the steady-state error (Fig. 5.1(b))") {
      CHECK(agent(*k10, "F1").error.mean < 0.05 * agent(*k1, "F1").error.mean);
    }
    THEN("the logistic gain reaches a steady-state error below the small constant gain's") {
      CHECK(agent(*logistic, "F1").error.mean < 0.05 * agent(*k1, "F1").error.mean);
      CHECK(agent(*logistic, "F1").transition.overshoot_post_pct <=
            agent(*k10, "F1").transition.overshoot_post_pct + 1.0);
    }
  }
}
