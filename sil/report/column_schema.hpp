// The units and meanings of the time-series columns (timeseries.csv, run.mat): one table of
// name patterns per run kind, for the columns each kind's Run::columns() writes
// (sil/kinds/consensus/consensus_columns.cpp, sil/kinds/teleop/teleop_run.cpp,
// sil/kinds/smms/smms_metrics.cpp). Units are SI strings (s, m, rad, N, N m, J, ms, m/s^2,
// rad^2/s, ...; "1" for dimensionless values and 0/1 flags). A norm over a full-pose vector
// whose position and orientation parts carry different units is "mixed(<position>,<orientation>)",
// e.g. mixed(m,1) for ||s|| with s = [e_p; quaternion error]. sil/report/README.md lists them.
//
// A column's unit depends on more than its name: the same "<arm>_theta" is a force in the
// position task space and a force/torque mix in the full pose, and "fe_x" is a teleoperation
// force but could be the x position of a consensus arm called "fe". The lookup therefore takes
// the run's context (kind, task space, arm names), which schema_context() reads off a scenario.
// A name no pattern knows is an UnknownColumnError, never a silent "unknown".
#pragma once

#include "sil/scenario/scenario.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil {

struct ColumnInfo {
  std::string unit;
  std::string description;
};

// The task space of the sliding-mode quantities (surface, gain, bounds, Theta_hat).
enum class SchemaSpace : std::uint8_t {
  kPosition,  // K = 3: end-effector position (chapter 6, consensus task_space = "position")
  kFullPose,  // [p; xi] (consensus task_space = "full_pose") or [p; e^a] twists (chapter 7)
};

struct SchemaContext {
  std::string kind = "consensus";  // kind_name(): "consensus", "teleop" or "smms"
  SchemaSpace space = SchemaSpace::kPosition;
  // The names the per-arm columns begin with ("<arm>_"); empty: any prefix ending in '_'.
  std::vector<std::string> arms;
};

class UnknownColumnError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

SchemaContext schema_context(const Scenario& sc);

// The unit and meaning of one column; throws UnknownColumnError naming the column and the kind
// (and std::invalid_argument for an unknown kind).
ColumnInfo column_info(std::string_view column, const SchemaContext& ctx);

// One column of a table: its CSV name, its field in run.mat (matlab_names.hpp) and its info.
struct ColumnSchema {
  std::string column;
  std::string mat_field;
  ColumnInfo info;
};

// The schema of a whole table, in column order; throws as column_info().
std::vector<ColumnSchema> column_schema(const SchemaContext& ctx,
                                        const std::vector<std::string>& columns);

// timeseries.schema.json: the format tag, the CSV's file name, the run's kind and scenario,
// then one {name, unit, description, mat_field} object per column in CSV order.
std::string schema_json(const Scenario& sc, const std::vector<ColumnSchema>& schema);

}  // namespace antsm::sil
