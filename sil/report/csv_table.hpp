// A time-series table recorded during a run and written once at the end as CSV (header row,
// then one row per sample, full double precision). The rows the run will record are reserved
// at set-up (exactly: sil/sim/run_size.hpp bounds them) so the step loop does not allocate;
// rows beyond expected_rows still append (the storage then grows).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace antsm::sil {

class CsvTable {
 public:
  CsvTable(std::vector<std::string> columns, std::size_t expected_rows);

  std::size_t column_count() const { return columns_.size(); }
  std::size_t row_count() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }

  // Index of a column by name; throws std::out_of_range naming the column.
  std::size_t column(const std::string& name) const;

  // Appends one row of column_count() values; throws std::invalid_argument otherwise.
  void append(std::span<const double> row);
  double at(std::size_t row, std::size_t col) const { return data_[row * columns_.size() + col]; }

  void write(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace antsm::sil
