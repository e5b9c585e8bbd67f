// Gilbert-Elliott packet loss (§3.4.3): a two-state Markov chain, Good and Bad, advanced
// once per packet, with a loss probability per state. The Simple Gilbert Model of (3.32)
// is loss_good = 0, loss_bad = 1; a memoryless (Bernoulli) loss of rate r is
// p_good_to_bad = r, p_bad_to_good = 1 - r, loss_good = 0, loss_bad = 1.
#pragma once

#include "sil/common/random.hpp"

#include <cstdint>
#include <string>

namespace antsm::sil {

struct GilbertElliottSpec {
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_good = 0.0;
  double loss_bad = 1.0;

  static GilbertElliottSpec none() { return {0.0, 1.0, 0.0, 0.0}; }
  static GilbertElliottSpec bernoulli(double rate) { return {rate, 1.0 - rate, 0.0, 1.0}; }

  // Stationary probability of Bad, pi_B = P_GB / (P_GB + P_BG).
  double stationary_bad() const;
  // Long-run loss rate pi_G loss_good + pi_B loss_bad.
  double loss_rate() const;
  // Mean sojourn in Bad, 1 / P_BG: the mean burst length of the Simple Gilbert Model.
  double mean_bad_sojourn() const { return 1.0 / p_bad_to_good; }
  // Throws std::invalid_argument naming `where` unless all four are probabilities and the
  // chain is irreducible (P_GB + P_BG > 0).
  void validate(const std::string& where) const;
};

class GilbertElliott {
 public:
  GilbertElliott(const GilbertElliottSpec& spec, std::uint64_t seed);
  // Advances the chain by one packet and returns true if that packet is lost.
  bool next_lost();
  bool bad() const { return bad_; }

 private:
  GilbertElliottSpec spec_;
  Random rng_;
  bool bad_ = false;
};

}  // namespace antsm::sil
