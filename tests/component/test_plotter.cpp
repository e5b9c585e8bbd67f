// The figures of a run (sil/report/plotter.hpp): what the kinds ask for, and one plotter
// process drawing them all from one CSV, with nothing half-written on failure.
#include "sil/report/csv_table.hpp"
#include "sil/report/plotter.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_kind.hpp"
#include "tests/support/source_dir.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {

namespace fs = std::filesystem;

std::string bundled_scenario(const std::string& name) {
  return (antsm::sil::source_dir() / "sil" / "scenarios" / (name + ".toml")).string();
}

const PlotFigure& figure(const std::vector<PlotFigure>& figs, const std::string& file) {
  const auto it =
      std::find_if(figs.begin(), figs.end(), [&](const PlotFigure& f) { return f.file == file; });
  if (it == figs.end()) {
    throw std::out_of_range("no figure " + file);
  }
  return *it;
}

// A small table with a leader, two torques, a link delay and a link loss column.
fs::path write_table(const fs::path& dir) {
  CsvTable t({"t_s", "L_x", "F1_x", "F1_tau1", "F1_tau2", "L_to_F1_age_ms", "L_to_F1_lost"}, 200);
  for (int k = 0; k < 200; ++k) {
    const double s = 0.01 * k;
    const std::array<double, 7> row{s,         std::sin(s),    0.9 * std::sin(s),      0.1 * s,
                                    -0.05 * s, 30.0 + (k % 7), k % 13 == 0 ? 1.0 : 0.0};
    t.append(row);
  }
  fs::create_directories(dir);
  t.write(dir / "timeseries.csv");
  return dir / "timeseries.csv";
}

TEST(Plotter, ConsensusFiguresCarryTheDriveLimitsAndAReadableNetwork) {
  const Scenario sc = load_scenario(bundled_scenario("omni-network-pd"));
  std::vector<std::string> cols{"t_s", "L_x", "L_y", "L_z"};
  for (const auto& a : sc.arms) {
    for (const char* c : {"_x", "_y", "_z", "_e", "_tau1", "_tau2", "_tau3"}) {
      cols.push_back(a.name + c);
    }
    cols.push_back("L_to_" + a.name + "_age_ms");
    cols.push_back("L_to_" + a.name + "_lost");
  }
  const auto figs = kind_of(sc).plots(sc, cols);
  const PlotFigure& torques = figure(figs, "torques.png");
  ASSERT_EQ(torques.panels.size(), sc.arms.size());
  for (std::size_t i = 0; i < sc.arms.size(); ++i) {
    EXPECT_EQ(torques.panels[i].limits, drive_torque_limits(sc.arms[i])) << sc.arms[i].name;
    EXPECT_EQ(torques.panels[i].limits.size(), 3U);
  }
  const PlotFigure& net = figure(figs, "network.png");
  ASSERT_EQ(net.panels.size(), 2U);
  EXPECT_EQ(net.panels[0].kind, PanelKind::kDistribution);
  EXPECT_EQ(net.panels[0].columns.size(), sc.arms.size());
  EXPECT_EQ(net.panels[1].kind, PanelKind::kEvents);
}

TEST(Plotter, DrawsEveryFigureInOneProcessAndLeavesNoScratchFiles) {
  const fs::path dir = test::scratch_path("plots");
  fs::remove_all(dir);
  const fs::path csv = write_table(dir);
  const std::vector<PlotFigure> figs{
      {"a.png", "positions", {{"x [m]", {"L_x", "F1_x"}}}},
      {"b.png", "torques", {{"F1 [N m]", {"F1_tau1", "F1_tau2"}, {0.3, 0.2}}}},
      {"c.png",
       "network",
       {{"delay [ms]", {"L_to_F1_age_ms"}, {}, PanelKind::kDistribution},
        {"lost", {"L_to_F1_lost"}, {}, PanelKind::kEvents}}}};
  draw_figures(csv, dir, figs, 0.5, 1.5);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.png", "b.png", "c.png", "timeseries.csv"}));
  for (const char* f : {"a.png", "b.png", "c.png"}) {
    EXPECT_GT(fs::file_size(dir / f), 1000U) << f;
  }
  fs::remove_all(dir);
}

TEST(Plotter, AMissingColumnFailsBeforeAnyFigureIsDrawn) {
  const fs::path dir = test::scratch_path("plots-bad");
  fs::remove_all(dir);
  const fs::path csv = write_table(dir);
  const std::vector<PlotFigure> figs{{"a.png", "fine", {{"x [m]", {"L_x"}}}},
                                     {"b.png", "broken", {{"y [m]", {"no_such_column"}}}}};
  EXPECT_THROW(draw_figures(csv, dir, figs, 0.0, 2.0), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  EXPECT_FALSE(fs::exists(dir / "b.png"));
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
    ++n;
  }
  EXPECT_EQ(n, 1U);  // the table only: no job file, no temporary image
  fs::remove_all(dir);
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// As a run uses it: the plotter starts first, the data is written while it loads, then it
// draws; two forked workers share the figures.
TEST(Plotter, StartedBeforeTheRunItDrawsWithTwoWorkers) {
  const fs::path dir = test::scratch_path("plots-early");
  fs::remove_all(dir);
  ASSERT_EQ(::setenv("ANTSM_PLOT_WORKERS", "2", 1), 0);
  Plotter plotter;
  ASSERT_EQ(::unsetenv("ANTSM_PLOT_WORKERS"), 0);
  const fs::path csv = write_table(dir);
  const std::vector<PlotFigure> figs{{"a.png", "positions", {{"x [m]", {"L_x", "F1_x"}}}},
                                     {"b.png", "torques", {{"F1 [N m]", {"F1_tau1"}, {0.3}}}},
                                     {"c.png", "more", {{"tau [N m]", {"F1_tau2"}}}}};
  plotter.draw(csv, dir, figs, 0.5, 1.5);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.png", "b.png", "c.png", "timeseries.csv"}));
  EXPECT_THROW(plotter.draw(csv, dir, figs, 0.5, 1.5), std::logic_error);
  fs::remove_all(dir);
}

// A run that fails leaves its plotter unused: it goes without drawing or writing anything.
TEST(Plotter, NeverAskedToDrawItLeavesNothing) {
  const fs::path dir = test::scratch_path("plots-unused");
  fs::remove_all(dir);
  fs::create_directories(dir);
  { const Plotter unused; }
  EXPECT_TRUE(entries(dir).empty());
  fs::remove_all(dir);
}

TEST(Plotter, AnInterpreterThatCannotStartIsAnErrorBeforeTheRun) {
  ASSERT_EQ(::setenv("ANTSM_PYTHON", "/nonexistent/python3", 1), 0);
  try {
    const Plotter p;
    ADD_FAILURE() << "a plotter started with a missing interpreter";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/python3"), std::string::npos) << e.what();
  }
  ASSERT_EQ(::unsetenv("ANTSM_PYTHON"), 0);
}

TEST(Plotter, ATableWithARaggedRowFailsAndDrawsNothing) {
  const fs::path dir = test::scratch_path("plots-ragged");
  fs::remove_all(dir);
  const fs::path csv = write_table(dir);
  {
    std::ofstream f(csv, std::ios::app);
    f << "2.5,1.0\n";  // two values where the header has seven
  }
  const std::vector<PlotFigure> figs{{"a.png", "positions", {{"x [m]", {"L_x"}}}}};
  EXPECT_THROW(draw_figures(csv, dir, figs, 0.0, 2.0), std::runtime_error);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"timeseries.csv"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace antsm::sil
