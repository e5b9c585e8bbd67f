// The figures of a run, described by its kind and drawn by one matplotlib process (Debian
// python3-matplotlib, sil/report/plot_timeseries.py) from one read of the time-series CSV.
// The interpreter is /usr/bin/python3 unless ANTSM_PYTHON names another one.
//
// Every time axis is t in seconds, with the metrics window [from_s, to_s] shaded; the
// leader's and every reference column (L_*, *_r_*, *ref*) are dashed; a panel's limits are
// drawn as +-limit lines (the drives' torque limits), or named in the legend when they lie far
// outside the data.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

enum class PanelKind : std::uint8_t {
  kLines,         // the columns against t
  kDistribution,  // each column's values as one box (e.g. a link's delay)
  kEvents,        // one row per column, a mark at every t where it is nonzero (e.g. a loss)
};

struct PlotPanel {
  std::string label;
  std::vector<std::string> columns;
  // +-limit lines, one per entry (kLines only). The {} keeps GCC's -Wmissing-field-initializers
  // quiet for panels written {label, columns}.
  std::vector<double> limits{};  // NOLINT(readability-redundant-member-init)
  PanelKind kind = PanelKind::kLines;
};

struct PlotFigure {
  std::string file;  // PNG name in the run folder
  std::string title;
  std::vector<PlotPanel> panels;
};

// The plotting process of one run, started before the run so that Python and matplotlib load
// on another core while the simulation computes; draw() hands it the job and waits for it.
// A plotter that is never asked to draw exits without drawing when this object goes. The
// plotter runs in its own process group; on a signal (interrupt.hpp) it and its workers are
// ended and waited for, and draw() throws Interrupted.
class Plotter {
 public:
  // Throws std::runtime_error when the interpreter cannot be started.
  Plotter();
  ~Plotter();
  Plotter(const Plotter&) = delete;
  Plotter& operator=(const Plotter&) = delete;
  Plotter(Plotter&&) = delete;
  Plotter& operator=(Plotter&&) = delete;

  // Draws every figure into dir (each PNG written to a temporary name, then renamed); throws
  // std::runtime_error naming the plotter's exit status on failure. Once per plotter.
  void draw(const std::filesystem::path& csv, const std::filesystem::path& dir,
            const std::vector<PlotFigure>& figures, double window_from_s, double window_to_s);

 private:
  int finish();  // closes the job channel and waits: the plotter's wait status

  std::string python_;
  int pid_ = -1;
  int channel_ = -1;  // our end of the plotter's stdin
};

// One plotter, started and used at once.
void draw_figures(const std::filesystem::path& csv, const std::filesystem::path& dir,
                  const std::vector<PlotFigure>& figures, double window_from_s, double window_to_s);

}  // namespace antsm::sil
