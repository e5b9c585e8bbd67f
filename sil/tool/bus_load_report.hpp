// `antsm bus-load`: the worst-case load of one arm's CAN bus for a configuration (the
// frames of firmware/protocol/joint_pdo.hpp, lengths of firmware/protocol/bus_load.hpp).
#pragma once

#include "firmware/protocol/bus_load.hpp"

#include <ostream>

namespace antsm::sil {

// Prints the budget table; returns 0 if the load is at or below limit, 1 otherwise.
int print_bus_load(std::ostream& out, const protocol::BusConfig& c, double limit);

}  // namespace antsm::sil
