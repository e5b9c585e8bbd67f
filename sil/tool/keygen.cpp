#include "sil/tool/keygen.hpp"

#include "sil/common/data_dir.hpp"
#include "sil/net/link_keys.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/tool/exit_codes.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <iostream>
#include <variant>

namespace antsm::sil {

namespace keygen_detail {
namespace {

// The agent indexes of a run of the scenario: the packets' sender and receiver fields.
std::vector<std::uint8_t> run_agents(const Scenario& sc) {
  if (std::holds_alternative<TeleopSpec>(sc.run)) {
    return {1, 2};  // sil/kinds/teleop/teleop_sites.hpp
  }
  if (std::holds_alternative<SmmsSpec>(sc.run)) {
    return {1, 2, 3};  // sil/kinds/smms/smms_setup.hpp
  }
  std::vector<std::uint8_t> a;
  for (std::size_t k = 0; k <= sc.arms.size(); ++k) {  // 0: the virtual leader
    a.push_back(static_cast<std::uint8_t>(k));
  }
  return a;
}

}  // namespace
}  // namespace keygen_detail

int cmd_keygen(const KeygenRequest& rq, OutputMode mode) {
  if ((rq.agents > 0) == !rq.scenario.empty()) {
    throw Rejected("keygen: give either --agents N or --scenario FILE");
  }
  if (rq.agents > 256) {
    throw Rejected("keygen: --agents " + std::to_string(rq.agents) +
                   ": expected at most 256 (agent indexes are one byte)");
  }
  if (rq.out.empty()) {
    throw Rejected("keygen: --out FILE is required (keys are never printed)");
  }
  if (std::filesystem::exists(rq.out) && !rq.force) {
    throw Rejected("keygen: " + rq.out.string() + " exists: expected a new file (or --force)");
  }
  std::vector<std::uint8_t> agents;
  if (rq.agents > 0) {
    for (int k = 0; k < rq.agents; ++k) {
      agents.push_back(static_cast<std::uint8_t>(k));
    }
  } else {
    try {
      agents = keygen_detail::run_agents(load_scenario(resolve_scenario(rq.scenario), rq.sets));
    } catch (const std::exception& e) {
      throw Rejected(e.what());
    }
  }
  const Keyring keys = random_keyring(agents);
  write_key_file(rq.out, keys);
  const auto links = static_cast<std::int64_t>(keys.entries().size());
  if (mode == OutputMode::kJson) {
    std::cout << toml::json_formatter{toml::table{
                     {"command", "keygen"},
                     {"file", rq.out.string()},
                     {"agents", static_cast<std::int64_t>(agents.size())},
                     {"links", links}}}
              << "\n";
  } else if (mode == OutputMode::kText) {
    std::cout << rq.out.string() << ": " << links << " link keys for " << agents.size()
              << " agents, mode 0600\n";
  }
  return kExitOk;
}

}  // namespace antsm::sil
