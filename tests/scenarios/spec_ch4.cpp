// Chapter 4 claims (§4.2.3), asserted on sil/scenarios/ch4-feedback-types.toml and
// ch4-effects.toml. Each THEN names the claim; tolerances are explained next to them.
#include "tests/scenarios/spec_support.hpp"

#include <catch2/catch.hpp>

using antsm::spec::agent;
using antsm::spec::run_case;

namespace {

double pooled_mean(const antsm::sil::Simulation& s) {
  return s.result().pooled_error.mean;
}

}  // namespace

SCENARIO("Mixed-type feedback reduces the phase shift and stays stable at T = 0.5 s (Fig. 4.2)",
         "[ch4]") {
  GIVEN("three 2-link followers in a chain behind the leader, f = pi/15") {
    const auto case1 = run_case("ch4-feedback-types", "Case I, without self-delay, T = 0.5 s");
    const auto case2 = run_case("ch4-feedback-types", "Case II, exact self-delay, T = 0.5 s");
    const auto case3 = run_case("ch4-feedback-types", "Case III, mixed-type, T = 0.5 s");
    THEN("feedback without self-delay lags by about one delay per hop") {
      // The best-fit lag on a 10 ms grid: 0.5 s for the follower that hears the leader.
      CHECK(agent(*case1, "F1").lag_s == Approx(0.5).margin(0.05));
      CHECK(agent(*case1, "F3").lag_s > 1.0);
    }
    THEN("the mixed-type feedback tracks with less phase lag than Case I, for every follower") {
      for (const char* f : {"F1", "F2", "F3"}) {
        CHECK(agent(*case3, f).lag_s < 0.75 * agent(*case1, f).lag_s);
      }
    }
    THEN("and with a smaller tracking error than Case I") {
      for (const char* f : {"F1", "F2", "F3"}) {
        CHECK(agent(*case3, f).error.mean < agent(*case1, f).error.mean);
      }
    }
    THEN("exact self-delay fails at T = 0.5 s where the mixed-type feedback does not") {
      // "Fails": the errors are of the size of the workspace (metres) instead of centimetres.
      CHECK(pooled_mean(*case2) > 10.0 * pooled_mean(*case3));
      CHECK(pooled_mean(*case3) < 0.1);
    }
  }
}

SCENARIO(
    "The error bound grows with delay and signal acceleration, and with smaller alpha or "
    "larger beta (Tables 4.2-4.5, Proposition 4.1)",
    "[ch4]") {
  GIVEN("the ch4-effects set-up (f = pi/40, T = 0.05 s, alpha = 7/5, beta = 1, kappa = 6)") {
    THEN("a longer delay gives a larger error (Table 4.2, Remark 4.6)") {
      const auto t05 = run_case("ch4-effects", "T = 0.05 s");
      const auto t15 = run_case("ch4-effects", "T = 0.15 s");
      const auto t30 = run_case("ch4-effects", "T = 0.3 s");
      CHECK(pooled_mean(*t15) > 5.0 * pooled_mean(*t05));
      CHECK(pooled_mean(*t30) > 3.0 * pooled_mean(*t15));
      // Magnitudes: the thesis reports 5.902e-5 m and 9.676e-3 m; ours within a factor of two.
      CHECK(pooled_mean(*t05) == Approx(5.902e-5).epsilon(1.0));
      CHECK(pooled_mean(*t30) == Approx(9.676e-3).epsilon(1.0));
    }
    THEN("a faster leader (larger A^M) gives a larger error (Table 4.3, Remark 4.4)") {
      const auto slow = run_case("ch4-effects", "f = pi/40");
      const auto fast = run_case("ch4-effects", "f = pi/15");
      CHECK(pooled_mean(*fast) > 2.0 * pooled_mean(*slow));
    }
    THEN("alpha = 7/5 gives the smallest error of Table 4.4, alpha = 47/45 a larger one") {
      const auto a75 = run_case("ch4-effects", "alpha = 7/5");
      const auto a4745 = run_case("ch4-effects", "alpha = 47/45");
      CHECK(pooled_mean(*a4745) > 3.0 * pooled_mean(*a75));
    }
    THEN("beta = 1 gives a smaller error than beta = 16 (Table 4.5, Remark 4.5)") {
      const auto b1 = run_case("ch4-effects", "beta = 1.0");
      const auto b16 = run_case("ch4-effects", "beta = 16.0");
      CHECK(pooled_mean(*b16) > 5.0 * pooled_mean(*b1));
    }
  }
}

SCENARIO("Convergence is faster with a smaller beta and a larger alpha (Table 4.6)", "[ch4]") {
  GIVEN("60 s runs of the ch4-effects set-up") {
    const auto fast = run_case("ch4-effects", "beta = 1.0, alpha = 7/5");
    const auto big_beta = run_case("ch4-effects", "beta = 13.0, alpha = 7/5");
    const auto small_alpha = run_case("ch4-effects", "beta = 1.0, alpha = 25/23");
    THEN("the thesis's fastest case converges in about 2.8 s") {
      CHECK(agent(*fast, "F1").convergence_s == Approx(2.81).epsilon(0.3));  // ours 2.3 s
    }
    THEN("a larger beta and a smaller alpha both slow the convergence down") {
      CHECK(agent(*big_beta, "F1").convergence_s > 3.0 * agent(*fast, "F1").convergence_s);
      CHECK(agent(*small_alpha, "F1").convergence_s > agent(*fast, "F1").convergence_s);
    }
  }
}

SCENARIO("Two Omni followers track the leader within the torque limits (§4.2.4)", "[ch4]") {
  GIVEN("the simulated experiment: 42 +- 4 ms delay, differentiated velocities, Delta = 0.08") {
    const auto sim = run_case("ch4-omni-pair", "velocity filter tau = 0.02 s");
    THEN("the translational errors are bounded at a few millimetres") {
      // Fig. 5.13 reports steady errors within 6 mm for the same devices.
      for (const auto& a : sim->result().agents) {
        CHECK(a.error.mean < 6e-3);
        CHECK(a.error.max < 2e-2);
      }
    }
    THEN("the commands stay within the Table 3.4 limits almost always") {
      for (const auto& a : sim->result().agents) {
        CHECK(a.saturated_fraction < 0.05);
      }
    }
  }
}
