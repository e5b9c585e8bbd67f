#include "sil/report/csv_table.hpp"

#include "sil/report/atomic_file.hpp"

#include <array>
#include <charconv>
#include <stdexcept>

namespace antsm::sil {

CsvTable::CsvTable(std::vector<std::string> columns, std::size_t expected_rows)
    : columns_(std::move(columns)) {
  data_.reserve(expected_rows * columns_.size());
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) {
      return i;
    }
  }
  throw std::out_of_range("no column '" + name + "' in the time series");
}

void CsvTable::append(std::span<const double> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("time-series row has " + std::to_string(row.size()) +
                                " values, expected " + std::to_string(columns_.size()));
  }
  data_.insert(data_.end(), row.begin(), row.end());
}

void CsvTable::write(const std::filesystem::path& path) const {
  AtomicFile f(path);
  auto& out = f.stream();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    out << (c > 0 ? "," : "") << columns_[c];
  }
  out << '\n';
  std::array<char, 32> buf{};
  const std::size_t n = columns_.size();
  for (std::size_t r = 0; r < row_count(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      // Shortest representation that round-trips exactly.
      const auto res = std::to_chars(buf.begin(), buf.end(), data_[r * n + c]);
      if (c > 0) {
        out << ',';
      }
      out.write(buf.data(), res.ptr - buf.data());
    }
    out << '\n';
  }
  f.commit();
}

}  // namespace antsm::sil
