#include "sil/net/gilbert_elliott.hpp"

#include <cmath>
#include <stdexcept>

namespace antsm::sil {

double GilbertElliottSpec::stationary_bad() const {
  return p_good_to_bad / (p_good_to_bad + p_bad_to_good);
}

double GilbertElliottSpec::loss_rate() const {
  const double pb = stationary_bad();
  return (1.0 - pb) * loss_good + pb * loss_bad;
}

void GilbertElliottSpec::validate(const std::string& where) const {
  const auto check = [&](double p, const char* name) {
    if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
      throw std::invalid_argument(where + "." + name + " = " + std::to_string(p) +
                                  "; expected a probability in [0, 1]");
    }
  };
  check(p_good_to_bad, "p_good_to_bad");
  check(p_bad_to_good, "p_bad_to_good");
  check(loss_good, "loss_good");
  check(loss_bad, "loss_bad");
  if (!(p_good_to_bad + p_bad_to_good > 0.0)) {
    throw std::invalid_argument(where +
                                ": p_good_to_bad + p_bad_to_good must be > 0 (else the chain "
                                "never leaves its first state)");
  }
}

// Starts in the stationary distribution.
GilbertElliott::GilbertElliott(const GilbertElliottSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(seed), bad_(rng_.bernoulli(spec_.stationary_bad())) {}

bool GilbertElliott::next_lost() {
  bad_ = bad_ ? !rng_.bernoulli(spec_.p_bad_to_good) : rng_.bernoulli(spec_.p_good_to_bad);
  return rng_.bernoulli(bad_ ? spec_.loss_bad : spec_.loss_good);
}

}  // namespace antsm::sil
