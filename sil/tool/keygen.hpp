// `antsm keygen`: a new key file of the authenticated agent link (sil/net/link_keys.hpp), one
// random key (libsodium's randombytes_buf) per directed link among the agents of a scenario
// or among agents 0 to N-1, written atomically with mode 0600. Keys are never printed.
#pragma once

#include "sil/tool/commands.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct KeygenRequest {
  int agents = 0;        // > 0: agents 0 to agents - 1
  std::string scenario;  // else: the run's agents (consensus 0..arms, teleop 1-2, SMMS 1-3)
  std::vector<std::string> sets;
  std::filesystem::path out;
  bool force = false;  // overwrite an existing file
};

int cmd_keygen(const KeygenRequest& rq, OutputMode mode);

}  // namespace antsm::sil
