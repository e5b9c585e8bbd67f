// run.mat: a run's time series, units, summary and scenario for MATLAB and GNU Octave (`load`),
// written with libmatio as an uncompressed MAT v5 file (what MATLAB's save -v6 writes; every
// MATLAB since 5 and Octave load it; zlib would cost four times the write time for 45 % of the
// size); MAT v7.3 (HDF5) only for a time series v5 cannot hold (2 GiB per variable). Like every
// output (atomic_file.hpp) it is written to run.mat.tmp.<pid> next to the target and renamed
// into place, so a failed write leaves no partial file. Variables:
//   ts            struct, one double column vector per time-series column (CSV order)
//   units         struct, the same fields: the unit string (column_schema.hpp)
//   descriptions  struct, the same fields: one line on the quantity
//   columns       1xN cell: the CSV column names, columns{k} is fieldnames(ts){k}
//   summary       struct nesting summary_values() (run_report.hpp): "agents.F1.error.mean" is
//                 summary.agents.F1.error.mean; plus run.simulated_s and run.control_steps
//   scenario      struct: name, file, thesis, kind, seed (uint64), duration_s,
//                 control_period_s, physics_step_s, record_period_s, metrics_from_s,
//                 metrics_to_s, overrides (cell of the --set assignments)
// Names that are not MATLAB identifiers are mapped by matlab_identifier(), made unique per
// struct by matlab_field_names() (matlab_names.hpp); sil/report/README.md states the rules.
#pragma once

#include "sil/report/column_schema.hpp"
#include "sil/report/csv_table.hpp"
#include "sil/report/matlab_names.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_result.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil {

enum class MatVersion : std::uint8_t {
  kAuto,  // v5, or v7.3 when the time series exceeds what v5 holds
  kV5,
  kV73,
};

// The version kAuto picks for a time series of rows x columns doubles.
MatVersion mat_version_for(std::size_t rows, std::size_t columns);

// Writes run.mat to path (the layout above); throws std::runtime_error naming the file and the
// variable on any matio failure, leaving no file behind.
void write_run_mat(const std::filesystem::path& path, const Scenario& sc, const RunResult& r,
                   const CsvTable& timeseries, const std::vector<ColumnSchema>& schema,
                   MatVersion version = MatVersion::kAuto);

// The names of the variables in a MAT file, in file order (for checks); throws naming the file.
std::vector<std::string> mat_variable_names(const std::filesystem::path& path);

}  // namespace antsm::sil
