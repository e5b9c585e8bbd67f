#include "sil/report/mat_file.hpp"

#include "sil/report/atomic_file.hpp"
#include "sil/report/run_report.hpp"

#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace antsm::sil {

namespace {

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarFree>;

// Where a failure is reported: the file and the variable being built or written.
struct Site {
  const std::filesystem::path& file;
  std::string variable;
};

[[noreturn]] void fail(const Site& site, const std::string& what) {
  throw std::runtime_error(site.file.string() + ": " + what + " (MAT variable '" + site.variable +
                           "', libmatio " + MATIO_VERSION_STR + ")");
}

VarPtr checked(VarPtr v, const Site& site, const char* what) {
  if (!v) {
    fail(site, std::string("libmatio could not create ") + what);
  }
  return v;
}

VarPtr double_array(const Site& site, std::vector<double> values, std::size_t rows) {
  std::array<std::size_t, 2> dims{rows, rows == 0 ? 0 : values.size() / rows};
  return checked(
      VarPtr(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims.data(), values.data(), 0)),
      site, "a double array");
}

VarPtr scalar(const Site& site, double v) {
  return double_array(site, {v}, 1);
}

VarPtr uint64_scalar(const Site& site, std::uint64_t v) {
  std::array<std::size_t, 2> dims{1, 1};
  return checked(VarPtr(Mat_VarCreate(nullptr, MAT_C_UINT64, MAT_T_UINT64, 2, dims.data(), &v, 0)),
                 site, "a uint64 scalar");
}

// A 1xN char row (0x0 for ""), written as UTF-16 code units, MATLAB's own: libmatio 1.5.23
// sizes a non-ASCII UTF-8 char array inside a compressed struct wrongly (Octave's load fails).
VarPtr text(const Site& site, std::string_view s) {
  std::vector<std::uint16_t> units = utf16_units(s);
  std::array<std::size_t, 2> dims{units.empty() ? 0U : 1U, units.size()};
  return checked(
      VarPtr(Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims.data(), units.data(), 0)),
      site, "a char array");
}

VarPtr cell_of_text(const Site& site, const std::vector<std::string>& items,
                    const char* name = nullptr) {
  std::array<std::size_t, 2> dims{items.empty() ? 0U : 1U, items.size()};
  VarPtr cell =
      checked(VarPtr(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims.data(), nullptr, 0)), site,
              "a cell array");
  for (std::size_t i = 0; i < items.size(); ++i) {
    VarPtr item = text(site, items[i]);
    matvar_t* raw = item.get();
    Mat_VarSetCell(cell.get(), static_cast<int>(i), item.release());
    if (Mat_VarGetCell(cell.get(), static_cast<int>(i)) != raw) {
      Mat_VarFree(raw);
      fail(site, "libmatio could not set cell " + std::to_string(i + 1));
    }
  }
  return cell;
}

// A 1x1 struct of the given fields (MATLAB names) and values, which it takes over.
VarPtr structure(const Site& site, const std::vector<std::string>& fields,
                 std::vector<VarPtr> values, const char* name = nullptr) {
  std::vector<const char*> names;
  names.reserve(fields.size());
  std::ranges::transform(fields, std::back_inserter(names),
                         [](const std::string& f) { return f.c_str(); });
  std::array<std::size_t, 2> dims{1, 1};
  VarPtr s = checked(VarPtr(Mat_VarCreateStruct(name, 2, dims.data(), names.data(),
                                                static_cast<unsigned>(names.size()))),
                     site, "a struct");
  for (std::size_t i = 0; i < values.size(); ++i) {
    matvar_t* raw = values[i].get();
    Mat_VarSetStructFieldByIndex(s.get(), i, 0, values[i].release());
    if (Mat_VarGetStructFieldByIndex(s.get(), i, 0) != raw) {
      Mat_VarFree(raw);
      fail(site, "libmatio could not set field '" + fields[i] + "'");
    }
  }
  return s;
}

// summary_values() as a tree of its dotted keys.
struct SummaryNode {
  std::string key;
  std::optional<double> value;
  std::vector<SummaryNode> children;
};

SummaryNode summary_tree(const std::map<std::string, double>& values) {
  SummaryNode root;
  for (const auto& [key, value] : values) {
    SummaryNode* node = &root;
    std::size_t from = 0;
    while (true) {
      const std::size_t dot = key.find('.', from);
      const std::string part = key.substr(from, dot == std::string::npos ? dot : dot - from);
      auto it = std::ranges::find(node->children, part, &SummaryNode::key);
      if (it == node->children.end()) {
        node->children.push_back(SummaryNode{part, std::nullopt, {}});
        it = std::prev(node->children.end());
      }
      node = &*it;
      if (dot == std::string::npos) {
        break;
      }
      from = dot + 1;
    }
    node->value = value;
  }
  return root;
}

// A leaf is a double; a node with children a struct (a value it also has goes to "value").
VarPtr summary_var(const Site& site, const SummaryNode& n, const char* name = nullptr) {
  if (n.children.empty() && n.value) {
    return scalar(site, *n.value);
  }
  std::vector<std::string> keys;
  std::vector<VarPtr> values;
  if (n.value) {
    keys.emplace_back("value");
    values.push_back(scalar(site, *n.value));
  }
  for (const SummaryNode& c : n.children) {
    keys.push_back(c.key);
    values.push_back(summary_var(site, c));
  }
  return structure(site, matlab_field_names(keys), std::move(values), name);
}

VarPtr scenario_var(const Site& site, const Scenario& sc) {
  std::vector<VarPtr> v;
  v.push_back(text(site, sc.name));
  v.push_back(text(site, sc.file));
  v.push_back(text(site, sc.thesis_section));
  v.push_back(text(site, kind_name(sc)));
  v.push_back(uint64_scalar(site, sc.seed));
  for (const double x : {sc.duration_s, sc.control_period_s, sc.physics_step_s, sc.record_period_s,
                         sc.metrics_from_s, sc.metrics_to_s}) {
    v.push_back(scalar(site, x));
  }
  v.push_back(cell_of_text(site, sc.overrides));
  return structure(
      site,
      {"name", "file", "thesis", "kind", "seed", "duration_s", "control_period_s", "physics_step_s",
       "record_period_s", "metrics_from_s", "metrics_to_s", "overrides"},
      std::move(v), "scenario");
}

// The time series: one field per column, or per column its unit or description.
enum class Per : std::uint8_t { kData, kUnit, kDescription };

VarPtr per_column(const Site& site, const CsvTable& t, const std::vector<ColumnSchema>& schema,
                  Per what) {
  std::vector<std::string> fields;
  std::vector<VarPtr> values;
  const std::size_t rows = t.row_count();
  for (std::size_t c = 0; c < schema.size(); ++c) {
    fields.push_back(schema[c].mat_field);
    if (what == Per::kData) {
      std::vector<double> col(rows);
      for (std::size_t r = 0; r < rows; ++r) {
        col[r] = t.at(r, c);
      }
      values.push_back(double_array(site, std::move(col), rows));
    } else {
      values.push_back(
          text(site, what == Per::kUnit ? schema[c].info.unit : schema[c].info.description));
    }
  }
  return structure(site, fields, std::move(values), site.variable.c_str());
}

// The temporary MAT file: removed unless commit() renamed it into place.
class MatOutput {
 public:
  MatOutput(std::filesystem::path target, MatVersion version, const std::string& header)
      : target_(std::move(target)), tmp_(target_.string() + ".tmp." + std::to_string(::getpid())) {
    const mat_ft ft = version == MatVersion::kV73 ? MAT_FT_MAT73 : MAT_FT_MAT5;
    mat_ = Mat_CreateVer(tmp_.c_str(), header.c_str(), ft);
    if (mat_ == nullptr) {
      throw std::runtime_error("cannot create " + tmp_.string() + " (for " + target_.string() +
                               ") with libmatio " + MATIO_VERSION_STR);
    }
  }
  MatOutput(const MatOutput&) = delete;
  MatOutput& operator=(const MatOutput&) = delete;
  MatOutput(MatOutput&&) = delete;
  MatOutput& operator=(MatOutput&&) = delete;
  ~MatOutput() {
    if (mat_ != nullptr) {
      Mat_Close(mat_);
    }
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }

  // Uncompressed: zlib saves 45 % of the file (doubles compress poorly) for four times the
  // write time, 0.13 s of CPU on a 20 s omni-network-pd run (sil/report/README.md).
  void write(const VarPtr& var, const Site& site) {
    if (Mat_VarWrite(mat_, var.get(), MAT_COMPRESSION_NONE) != 0) {
      fail(site, "libmatio could not write the variable to " + tmp_.string());
    }
  }

  void commit() {
    mat_t* m = std::exchange(mat_, nullptr);
    if (Mat_Close(m) != 0) {
      throw std::runtime_error("write failed for " + target_.string() + " (closing " +
                               tmp_.string() + ")");
    }
    rename_into_place(tmp_, target_);
    committed_ = true;
  }

 private:
  std::filesystem::path target_;
  std::filesystem::path tmp_;
  mat_t* mat_ = nullptr;
  bool committed_ = false;
};

}  // namespace

MatVersion mat_version_for(std::size_t rows, std::size_t columns) {
  // v5 element sizes are 32-bit and MATLAB loads at most 2 GiB per variable; 64 MiB of margin
  // for the element headers.
  constexpr double kV5Bytes = 2147483648.0 - 67108864.0;
  const double bytes = 8.0 * static_cast<double>(rows) * static_cast<double>(columns);
  return bytes > kV5Bytes ? MatVersion::kV73 : MatVersion::kV5;
}

void write_run_mat(const std::filesystem::path& path, const Scenario& sc, const RunResult& r,
                   const CsvTable& timeseries, const std::vector<ColumnSchema>& schema,
                   MatVersion version) {
  if (schema.size() != timeseries.column_count()) {
    throw std::invalid_argument(path.string() + ": schema of " + std::to_string(schema.size()) +
                                " columns for a time series of " +
                                std::to_string(timeseries.column_count()));
  }
  if (version == MatVersion::kAuto) {
    version = mat_version_for(timeseries.row_count(), timeseries.column_count());
  }
  const std::string header =
      std::string("MATLAB 5.0 MAT-file, antsm run.mat layout 1, scenario ") + sc.name;
  MatOutput out(path, version, header.substr(0, 116));
  const auto put = [&](const char* name, const auto& build) {
    const Site site{path, name};
    out.write(build(site), site);
  };
  put("ts", [&](const Site& s) { return per_column(s, timeseries, schema, Per::kData); });
  put("units", [&](const Site& s) { return per_column(s, timeseries, schema, Per::kUnit); });
  put("descriptions",
      [&](const Site& s) { return per_column(s, timeseries, schema, Per::kDescription); });
  put("columns", [&](const Site& s) {
    std::vector<std::string> names;
    std::ranges::transform(schema, std::back_inserter(names), &ColumnSchema::column);
    return cell_of_text(s, names, "columns");
  });
  put("summary", [&](const Site& s) {
    std::map<std::string, double> values = summary_values(sc, r);
    values.emplace("run.simulated_s", r.simulated_s);
    values.emplace("run.control_steps", static_cast<double>(r.control_steps));
    return summary_var(s, summary_tree(values), "summary");
  });
  put("scenario", [&](const Site& s) { return scenario_var(s, sc); });
  out.commit();
}

std::vector<std::string> mat_variable_names(const std::filesystem::path& path) {
  const std::unique_ptr<mat_t, int (*)(mat_t*)> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY),
                                                    &Mat_Close);
  if (!mat) {
    throw std::runtime_error("cannot open " + path.string() + " as a MAT file (libmatio " +
                             MATIO_VERSION_STR + ")");
  }
  std::vector<std::string> names;
  while (VarPtr v = VarPtr(Mat_VarReadNextInfo(mat.get()))) {
    names.emplace_back(v->name != nullptr ? v->name : "");
  }
  return names;
}

}  // namespace antsm::sil
