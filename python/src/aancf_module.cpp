/// The compiled part of the Python package aancf (python/aancf): glue only. The scenario reader with its
/// overrides (aancf/scenario/scenario_overrides.hpp), aancf-run's runner (examples/run/scenario_runner.hpp) and the
/// stepped dynamic analysis (examples/run/scenario_simulation.hpp) are compiled at -O2 in aancf_scenario_runner and
/// the instance libraries; every call that runs a simulation releases the GIL.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <aancf/scenario/read_scenario.hpp>
#include <aancf/scenario/scenario_overrides.hpp>
#include <aancf/version.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scenario_runner.hpp"
#include "scenario_simulation.hpp"

namespace nb = nanobind;
namespace scenarios = aancf::scenarios;

namespace {

using override_list = std::vector<std::pair<std::string, std::string>>;

/// The scenario text parsed with its overrides set (scenario_overrides.hpp).
toml::table parse(const std::string& text, const std::string& origin, const override_list& overrides) {
    std::vector<scenarios::scenario_override> o;
    for (const auto& [key, value] : overrides) o.push_back({key, value});
    return scenarios::parse_with_overrides(text, origin, o);
}

/// The scenario of text with its overrides, checked by the library's reader.
scenarios::scenario read(const std::string& text, const std::string& origin, const override_list& overrides) {
    return scenarios::read_scenario_table(parse(text, origin, overrides), origin);
}

/// What the Python layer needs to know of a checked scenario, and its canonical text (the study's hash).
nb::dict describe(const std::string& text, const std::string& origin, const override_list& overrides) {
    const toml::table root = parse(text, origin, overrides);
    const scenarios::scenario s = scenarios::read_scenario_table(root, origin);
    const auto p = aancf_runner::prepare_run(s, origin, "", true, true);  // the program layer's checks too
    nb::dict d;
    d["canonical"] = scenarios::scenario_text(root);
    d["analysis"] = s.analysis.type;
    d["dim"] = s.cable.dim;
    d["length"] = s.cable.length;
    d["adaptive"] = s.adaptive;
    if (s.analysis.type == "dynamic") {
        d["t_end"] = s.analysis.t_end;
        d["dt"] = s.analysis.dt;
        d["output_times"] = aancf_program::output_times(p);
    }
    return d;
}

/// aancf-run of the scenario into the folder out: its exit status (the files say the rest).
int run(const std::string& text, const std::string& origin, const override_list& overrides, const std::string& out,
        bool quiet, bool overwrite) {
    const scenarios::scenario s = read(text, origin, overrides);
    const auto p = aancf_runner::prepare_run(s, origin, out, quiet, overwrite);
    nb::gil_scoped_release release;
    return aancf_runner::run_analysis(s, p, origin, out, quiet, overwrite, false);
}

std::unique_ptr<aancf_runner::scenario_simulation> make_simulation(const std::string& text, const std::string& origin,
                                                                   const override_list& overrides) {
    const scenarios::scenario s = read(text, origin, overrides);
    const auto p = aancf_runner::prepare_run(s, origin, "", true, true);
    nb::gil_scoped_release release;  // the static start and the initial mesh's adaptation compute
    return aancf_runner::scenario_simulation::make(s, p);
}

/// Raises the package's ScenarioError (aancf/_errors.py) with the message, the key and the line.
void raise_scenario_error(const std::string& message, const std::string& key, std::size_t line) {
    nb::object type = nb::module_::import_("aancf._errors").attr("ScenarioError");
    nb::object error = type(message, key, line);
    PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace

NB_MODULE(_aancf, m) {
    m.doc() = "aancf's compiled core: the scenario reader, aancf-run's runner and the stepped dynamic analysis";
    m.attr("version") = aancf::version_string;

    nb::register_exception_translator([](const std::exception_ptr& p, void*) {
        try {
            std::rethrow_exception(p);
        } catch (const scenarios::scenario_error& e) {
            raise_scenario_error(e.what(), e.key(), e.line());
        } catch (const aancf::step_failure& e) {
            nb::object type = nb::module_::import_("aancf._errors").attr("StepFailure");
            PyErr_SetString(type.ptr(), e.what());
        } catch (const std::invalid_argument& e) {  // the model or the program layer's checks (aancf-run's exit 2)
            raise_scenario_error(e.what(), "", 0);
        }
    });

    m.def("describe", &describe, nb::arg("text"), nb::arg("origin"), nb::arg("overrides"),
          "The checked scenario's canonical text (dict key 'canonical'), analysis, dim, length [m], and for a dynamic "
          "analysis t_end [s], dt [s] and output_times [s]. Raises ScenarioError naming the key and line.");
    m.def(
        "run", &run, nb::arg("text"), nb::arg("origin"), nb::arg("overrides"), nb::arg("out"), nb::arg("quiet"),
        nb::arg("overwrite"),
        "Runs the scenario as aancf-run does into the folder out; returns aancf-run's exit status. Releases the GIL.");

    nb::class_<aancf_runner::simulation_counters>(m, "Counters")
        .def_ro("steps", &aancf_runner::simulation_counters::steps)
        .def_ro("rejected_steps", &aancf_runner::simulation_counters::rejected_steps)
        .def_ro("newton_iterations", &aancf_runner::simulation_counters::newton_iterations)
        .def_ro("factorizations", &aancf_runner::simulation_counters::factorizations);

    using simulation = aancf_runner::scenario_simulation;
    nb::class_<simulation>(m, "CoreSimulation")
        .def("advance_to", &simulation::advance_to, nb::arg("t"), nb::call_guard<nb::gil_scoped_release>(),
             "Integrates to time t [s] (the last step ends on t). Releases the GIL.")
        .def_prop_ro("time", &simulation::time, "[s]")
        .def_prop_ro("dim", &simulation::dim)
        .def_prop_ro("element_count", &simulation::element_count)
        .def_prop_ro("q", &simulation::q, "nodal coordinates (r, r_x per node) [m, -]")
        .def_prop_ro("q_dot", &simulation::q_dot, "their rates [m/s, 1/s]")
        .def_prop_ro("nodes", &simulation::nodes, "node positions, one row per node [m]")
        .def_prop_ro("node_s", &simulation::node_s, "the nodes' reference arc lengths [m]")
        .def_prop_ro("tip", &simulation::tip, "the last node of the initial mesh [m]")
        .def_prop_ro("counters", &simulation::counters);
    m.def("make_simulation", &make_simulation, nb::arg("text"), nb::arg("origin"), nb::arg("overrides"),
          "The scenario's dynamic analysis at its initial state. Raises ScenarioError.");
}
