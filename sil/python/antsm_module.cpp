// The Python module `import antsm`: load a SIL scenario (a file, a bundled name or TOML text,
// with the CLI's --set overrides), run it without the GIL, and read its summary and time series
// as Python and NumPy objects; optionally write the run folder `antsm run` writes. Errors are
// the CLI's messages: antsm.ScenarioError (a ValueError) for scenario and TOML errors, the
// usual pybind11 translation for the rest. Usage: sil/python/README.md.
#include "sil/common/data_dir.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/scenario_list.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#ifndef ANTSM_VERSION
#error "ANTSM_VERSION (the CMake project version) must be defined"
#endif

namespace {

namespace py = pybind11;
namespace fs = std::filesystem;
using antsm::sil::Scenario;
using antsm::sil::Simulation;

// What Python passes as overrides: one "dotted.key=value" or a list of them.
using Overrides = std::variant<std::string, std::vector<std::string>>;

std::vector<std::string> override_list(const Overrides& o) {
  if (const auto* one = std::get_if<std::string>(&o)) {
    return {*one};
  }
  return std::get<std::vector<std::string>>(o);
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Where a scenario came from: a [[case]] of it, or further overrides, load it again as
// `antsm run --case` does.
struct Source {
  bool is_text = false;
  std::string path_or_text;
  std::string name;  // text: the name its messages and Scenario::file use
};

Scenario load_source(const Source& s, const std::vector<std::string>& overrides) {
  return s.is_text ? antsm::sil::load_scenario_text(s.path_or_text, overrides, s.name)
                   : antsm::sil::load_scenario(s.path_or_text, overrides);
}

py::list reference_list(const std::vector<antsm::sil::ThesisReference>& refs) {
  py::list out;
  for (const auto& r : refs) {
    out.append(py::dict(py::arg("label") = r.label, py::arg("metric") = r.metric,
                        py::arg("value") = r.value, py::arg("unit") = r.unit));
  }
  return out;
}

class PyScenario {
 public:
  PyScenario(Source source, const std::vector<std::string>& overrides)
      : source_(std::move(source)), sc_(load_source(source_, overrides)) {}

  const Scenario& get() const { return sc_; }

  // The scenario with more overrides and, like `antsm run --case NAME`, one [[case]]'s.
  PyScenario with(const std::vector<std::string>& more,
                  const std::optional<std::string>& case_name) const {
    std::vector<std::string> sets = joined(sc_.overrides, more);
    if (case_name) {
      const auto it = std::find_if(sc_.cases.begin(), sc_.cases.end(),
                                   [&](const auto& c) { return c.name == *case_name; });
      if (it == sc_.cases.end()) {
        throw antsm::sil::ScenarioError(sc_.file + ": no [[case]] named \"" + *case_name + "\"");
      }
      sets = joined(std::move(sets), it->sets);
    }
    return {source_, sets};
  }

  py::list cases() const {
    py::list out;
    for (const auto& c : sc_.cases) {
      out.append(py::dict(py::arg("name") = c.name, py::arg("group") = c.group,
                          py::arg("overrides") = c.sets,
                          py::arg("references") = reference_list(c.references)));
    }
    return out;
  }

  std::vector<std::string> arms() const {
    std::vector<std::string> out;
    out.reserve(sc_.arms.size());
    for (const auto& a : sc_.arms) {
      out.push_back(a.name);
    }
    return out;
  }

 private:
  Source source_;
  Scenario sc_;
};

// Calls progress(fraction) if it is a callable and lets Ctrl-C stop the run: both with the GIL,
// about 20 times a second of wall time (Simulation::run).
std::function<void(double)> progress_hook(const py::object& progress) {
  return [&progress](double fraction) {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      throw py::error_already_set();
    }
    if (!progress.is_none()) {
      progress(fraction);
    }
  };
}

class PyRun {
 public:
  PyRun(PyScenario scenario, std::unique_ptr<Simulation> sim)
      : scenario_(std::move(scenario)), sim_(std::move(sim)) {}

  const PyScenario& scenario() const { return scenario_; }
  const antsm::sil::RunResult& result() const { return sim_->result(); }
  const std::vector<std::string>& columns() const { return sim_->timeseries().columns(); }

  bool diverged() const {
    const auto& agents = result().agents;
    return std::any_of(agents.begin(), agents.end(), [](const auto& a) { return a.diverged; });
  }

  // summary.json as Python objects (json.loads of the same text).
  py::object summary() {
    if (!summary_) {
      const std::string text = antsm::sil::summary_json(sim_->scenario(), result());
      summary_ = py::module_::import("json").attr("loads")(text);
    }
    return summary_;
  }

  std::map<std::string, double> values() const {
    return antsm::sil::summary_values(sim_->scenario(), result());
  }

  // The time series column by column: one read-only array of shape (columns, rows).
  py::object by_column() {
    if (!table_) {
      const antsm::sil::CsvTable& t = sim_->timeseries();
      const auto cols = static_cast<py::ssize_t>(t.column_count());
      const auto rows = static_cast<py::ssize_t>(t.row_count());
      py::array_t<double> a({cols, rows});
      auto w = a.mutable_unchecked<2>();
      for (py::ssize_t c = 0; c < cols; ++c) {
        for (py::ssize_t r = 0; r < rows; ++r) {
          w(c, r) = t.at(static_cast<std::size_t>(r), static_cast<std::size_t>(c));
        }
      }
      a.attr("setflags")(py::arg("write") = false);
      table_ = a;
    }
    return table_;
  }

  py::dict timeseries() {
    const py::object a = by_column();
    py::dict out;
    for (std::size_t c = 0; c < columns().size(); ++c) {
      out[py::str(columns()[c])] = a[py::int_(c)];
    }
    return out;
  }

  py::object column(const std::string& name) {
    const auto& cols = columns();
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it == cols.end()) {
      throw py::key_error("no column '" + name + "' in the time series");
    }
    return by_column()[py::int_(it - cols.begin())];
  }

  void write(const fs::path& out, bool plots) const {
    const bool draw = plots && sim_->scenario().plots;
    const py::gil_scoped_release nogil;
    antsm::sil::write_run_outputs(*sim_, out, draw);
  }

 private:
  PyScenario scenario_;
  std::unique_ptr<Simulation> sim_;
  py::object summary_;
  py::object table_;
};

// One run, as `antsm run` does it (run_scenario.cpp) but keeping the simulation; the GIL is
// released from the set-up to the last file written.
PyRun run(const PyScenario& s, const std::optional<fs::path>& out, bool plots,
          const py::object& progress) {
  const bool draw = out && plots && s.get().plots;
  const auto hook = progress_hook(progress);
  std::unique_ptr<Simulation> sim;
  {
    const py::gil_scoped_release nogil;
    std::optional<antsm::sil::Plotter> plotter;  // loads while the run computes
    if (draw) {
      plotter.emplace();
    }
    sim = std::make_unique<Simulation>(s.get());
    sim->run(hook);
    if (out) {
      antsm::sil::write_run_outputs(*sim, *out, draw, plotter ? &*plotter : nullptr);
    }
  }
  return {s, std::move(sim)};
}

// `antsm list` as a dict: name -> title.
py::dict list_scenarios() {
  py::dict out;
  for (const auto& e : antsm::sil::bundled_scenarios()) {
    out[py::str(e.name)] = e.title;
  }
  return out;
}

PyScenario load(const fs::path& scenario, const Overrides& overrides,
                const std::optional<std::string>& case_name) {
  const PyScenario s({false, antsm::sil::resolve_scenario(scenario.string()), ""},
                     override_list(overrides));
  return case_name ? s.with({}, case_name) : s;
}

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario",
                         "A validated scenario (antsm.load / antsm.loads); immutable: "
                         "with_overrides() and case() return new ones.")
      .def_property_readonly("name", [](const PyScenario& s) { return s.get().name; })
      .def_property_readonly("description", [](const PyScenario& s) { return s.get().description; })
      .def_property_readonly("thesis", [](const PyScenario& s) { return s.get().thesis_section; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.get().file; })
      .def_property_readonly(
          "kind", [](const PyScenario& s) { return std::string(antsm::sil::kind_name(s.get())); })
      .def_property_readonly("duration_s", [](const PyScenario& s) { return s.get().duration_s; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.get().seed; })
      .def_property_readonly("control_period_s",
                             [](const PyScenario& s) { return s.get().control_period_s; })
      .def_property_readonly("record_period_s",
                             [](const PyScenario& s) { return s.get().record_period_s; })
      .def_property_readonly(
          "overrides", [](const PyScenario& s) { return s.get().overrides; },
          "the --set assignments applied, in order")
      .def_property_readonly("arms", &PyScenario::arms, "the [[arm]] names")
      .def_property_readonly(
          "references", [](const PyScenario& s) { return reference_list(s.get().references); },
          "the [[reference]] thesis values: dicts of label, metric, value, unit")
      .def_property_readonly("cases", &PyScenario::cases,
                             "the [[case]] variants: dicts of name, group, overrides, references "
                             "(per-agent metrics)")
      .def(
          "describe",
          [](const PyScenario& s) { return antsm::sil::kind_of(s.get()).describe(s.get()); },
          "One line on the run, as `antsm check` prints it.")
      .def(
          "with_overrides",
          [](const PyScenario& s, const Overrides& overrides,
             const std::optional<std::string>& case_name) {
            return s.with(override_list(overrides), case_name);
          },
          py::arg("overrides"), py::arg("case") = py::none(),
          "The scenario loaded again with more --set overrides (after its own) and, like "
          "`antsm run --case`, one [[case]]'s.")
      .def(
          "case", [](const PyScenario& s, const std::string& name) { return s.with({}, name); },
          py::arg("name"), "The [[case]] of this name, as `antsm run --case NAME` runs it.")
      .def("run", &run, py::arg("out") = py::none(), py::arg("plots") = false,
           py::arg("progress") = py::none(),
           "Runs the scenario (see antsm.run); a scenario with [[case]]s runs as written.")
      .def("__repr__", [](const PyScenario& s) {
        return "<antsm.Scenario " + s.get().name + " (" + s.get().file + ")>";
      });
}

void bind_run(py::module_& m) {
  py::class_<PyRun>(m, "Run", "A finished run: its figures, summary and time series.")
      .def_property_readonly("scenario", &PyRun::scenario)
      .def_property_readonly("simulated_s", [](const PyRun& r) { return r.result().simulated_s; })
      .def_property_readonly("wall_s", [](const PyRun& r) { return r.result().wall_s; })
      .def_property_readonly("control_steps",
                             [](const PyRun& r) { return r.result().control_steps; })
      .def_property_readonly("diverged", &PyRun::diverged, "whether an agent diverged")
      .def_property_readonly("summary", &PyRun::summary,
                             "summary.json as a dict (json.loads of the same text)")
      .def_property_readonly("values", &PyRun::values,
                             "the flat summary: 'agents.F1.error.mean' -> float")
      .def_property_readonly("columns", &PyRun::columns, "the time-series columns, in order")
      .def_property_readonly("timeseries", &PyRun::timeseries,
                             "column -> read-only 1-D float64 array, in column order")
      .def_property_readonly(
          "data", [](PyRun& r) { return r.by_column().attr("T"); },
          "the time series as one read-only array of shape (rows, columns)")
      .def("__getitem__", &PyRun::column, py::arg("column"))
      .def("write", &PyRun::write, py::arg("out"), py::arg("plots") = false,
           "Writes the run folder of `antsm run`: report.md, summary.json, timeseries.csv and, "
           "with plots, the PNG plots.")
      .def("__repr__", [](const PyRun& r) {
        return "<antsm.Run " + r.scenario().get().name + ": " +
               std::to_string(r.result().simulated_s) + " s simulated>";
      });
}

void bind_functions(py::module_& m) {
  m.def("load", &load, py::arg("scenario"), py::arg("overrides") = std::vector<std::string>{},
        py::arg("case") = py::none(),
        "Loads a scenario file, or a bundled scenario by name (antsm.list_scenarios()), with "
        "--set overrides ('dotted.key=value') and optionally one [[case]].");
  m.def(
      "loads",
      [](const std::string& text, const Overrides& overrides, const std::string& name) {
        return PyScenario({true, text, name}, override_list(overrides));
      },
      py::arg("text"), py::arg("overrides") = std::vector<std::string>{},
      py::arg("name") = "<string>",
      "Loads a scenario from TOML text; name stands for its file in messages, and relative "
      "paths in it resolve against name's folder.");
  m.def(
      "run",
      [](const std::variant<fs::path, PyScenario>& scenario, const Overrides& overrides,
         const std::optional<std::string>& case_name, const std::optional<fs::path>& out,
         bool plots, const py::object& progress) {
        const auto* given = std::get_if<PyScenario>(&scenario);
        const PyScenario s = given != nullptr
                                 ? given->with(override_list(overrides), case_name)
                                 : load(std::get<fs::path>(scenario), overrides, case_name);
        return run(s, out, plots, progress);
      },
      py::arg("scenario"), py::arg("overrides") = std::vector<std::string>{},
      py::arg("case") = py::none(), py::arg("out") = py::none(), py::arg("plots") = false,
      py::arg("progress") = py::none(),
      "Runs a scenario (an antsm.Scenario, a file or a bundled name) without the GIL and returns "
      "an antsm.Run. out: also write the run folder as `antsm run --out` does (plots only with "
      "plots=True). progress: called with the fraction done, about 20 times a second.");
  m.def("list_scenarios", &list_scenarios,
        "bundled scenario name -> its title (the first paragraph of its header), as `antsm list`");
  m.def(
      "data_dir", [] { return antsm::sil::data_dir(); },
      "antsm's data folder (bundled scenarios, plot script)");
}

}  // namespace

PYBIND11_MODULE(antsm, m) {
  m.doc() =
      "antsm: software-in-the-loop runs of the thesis's networked manipulators.\n\n"
      "  run = antsm.run('omni-network-pd', overrides=['scenario.duration_s=2'])\n"
      "  run.values['agents.F1.error.mean'], run.timeseries['t_s'], run.summary['run']\n\n"
      "Scenario and TOML errors raise antsm.ScenarioError (a ValueError) with the message "
      "the antsm CLI prints after 'antsm: '.";
  m.attr("__version__") = ANTSM_VERSION;
  py::register_exception<antsm::sil::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  bind_scenario(m);
  bind_run(m);
  bind_functions(m);
}
