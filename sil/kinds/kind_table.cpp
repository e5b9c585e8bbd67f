// The kind table: every kind of run the SIL has, by name (sil/sim/run_kind.hpp). A scenario's
// kind is the kind of its RunSpec (scenario.hpp): [leader] with [controller], [teleop] or
// [smms].
#include "sil/sim/run_kind.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace antsm::sil {

namespace {

const std::array<const RunKind*, 3>& kinds() {
  static const std::array<const RunKind*, 3> k{&registered_kind<ConsensusSpec>(),
                                               &registered_kind<TeleopSpec>(),
                                               &registered_kind<SmmsSpec>()};
  return k;
}

}  // namespace

const RunKind* find_kind(const std::string& name) {
  for (const RunKind* k : kinds()) {
    if (name == k->name()) {
      return k;
    }
  }
  return nullptr;
}

const RunKind& kind_of(const Scenario& sc) {
  const RunKind* k = find_kind(kind_name(sc));
  if (k == nullptr) {
    throw std::logic_error(std::string("no run kind is registered as ") + kind_name(sc));
  }
  return *k;
}

}  // namespace antsm::sil
