// The harness demo (sil/scenarios/omni-network-pd.toml): four Omnis under a baseline
// consensus PD over a delayed, lossy, weakly connected network. Not a thesis result; these
// specs pin down the behaviour the thesis's problem statement (§4.1) describes for feedback
// without self-delay, and that the network impairments are the configured ones.
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

using antsm::spec::agent;

SCENARIO("Omni followers track a virtual leader over a delayed, lossy network", "[demo]") {
  GIVEN("the bundled omni-network-pd scenario (20 s, 30 +- 5 ms delay, bursty loss)") {
    const auto sim = antsm::spec::run("omni-network-pd");
    const auto& r = sim->result();

    THEN("no arm diverges and every control step produced a finite torque") {
      for (const auto& a : r.agents) {
        CHECK_FALSE(a.diverged);
        CHECK(a.rejected_steps == 0);
      }
    }
    THEN("every follower tracks the leader within 3 cm (median, from 5 s)") {
      // A PD law with 20 % model uncertainty keeps a few millimetres to centimetres of error;
      // 3 cm is a tenth of the Omni's workspace.
      for (const auto& a : r.agents) {
        CHECK(a.error.median < 0.03);
      }
    }
    THEN("followers further from the leader lag more (the phase shift of §4.1)") {
      // F1 hears the leader directly, F2 only through F1: its error is larger. The margin
      // (20 %) is well above the run-to-run scatter of the medians under other seeds.
      CHECK(agent(*sim, "F2").error.median > 1.2 * agent(*sim, "F1").error.median);
    }
    THEN("the measured loss matches the Gilbert-Elliott parameters") {
      // pi_B = 0.02 / 0.42 = 4.76 %; 20,001 packets per link with mean burst 2.5: the standard
      // error of the loss rate is about 0.35 %, so 1.5 % is more than four standard errors.
      for (const auto& l : r.links) {
        CHECK(std::abs(l.stats.loss_rate() - 0.02 / 0.42) < 0.015);
        CHECK(l.stats.delay_min_s >= 0.025 - 1e-12);
        CHECK(l.stats.delay_max_s <= 0.035 + 1e-12);
      }
    }
  }
}
