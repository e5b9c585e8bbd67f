// What every report page shares: number formats, the page head, the network and CAN-bus
// tables, box-statistics rows and summary keys. One place, so the pages of the run kinds
// (sil/kinds/*) read alike.
#pragma once

#include "firmware/math/types.hpp"
#include "sil/report/metrics.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_result.hpp"

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace antsm::sil {

// Scientific and fixed notation; "n/a" for NaN, "inf" / "-inf" for infinities.
std::string sci(double v, int digits = 3);
std::string fixed(double v, int digits = 3);
std::string milli(double v);                     // fixed, in units of 10^-3
std::string vec(const Vec3& v, int digits = 3);  // [x, y, z], fixed
std::string list(const std::vector<double>& v);  // [a, b, ...]
const char* yes(bool b);

// The keys <prefix>.mean, .stddev, .median, .max, .min of b.
void put_box(std::map<std::string, double>& v, const std::string& prefix, const BoxStats& b);
// A table row: label, then mean, SD, median, max and min of b times scale, then thesis.
void box_row(std::ostream& m, const std::string& label, const BoxStats& b, double scale,
             const std::string& thesis);
// The header of box_row's table, after the label column's own header.
inline constexpr const char* kBoxHeader =
    " | mean | SD | median | max | min | thesis |\n| --- | --- | --- | --- | --- | --- | --- |\n";

// "# name (what)", the description, where the scenario comes from, and the run's timing.
void write_page_head(std::ostream& m, const Scenario& sc, const RunResult& r,
                     const std::string& what);
// The "Against the thesis" table of the scenario's [[reference]] values beside ours (nothing
// without references).
std::string thesis_reference_section(const Scenario& sc, const RunResult& r);
// Every network link: packets, loss, delays the channel drew and the receiver saw.
void write_network_table(std::ostream& m, const RunResult& r);
// Each arm's CAN bus when the controllers ran inside the nodes (or that they did not).
void write_bus_section(std::ostream& m, const RunResult& r);
// "**X diverged**" for each agent whose plant did.
void write_divergence(std::ostream& m, const AgentResult& a);

}  // namespace antsm::sil
