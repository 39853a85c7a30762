#pragma once
/// @file falling_cable_model.hpp
/// The paper's benchmark (THEORY.md section 5) as a program model (examples/common/program.hpp): a cable
/// of 3 m, clamped (or pinned) at x = 0, released horizontally at rest under gravity. Its defaults are
/// the paper's values and THEORY.md's assumptions; its own option is --support.
///
///     falling_cable_model model;
///     aancf_program::program_parameters p;       // uniform 6 elements, 3 s, dt = 2.5e-4 s
///     p.output.out = "out/uniform6";
///     auto summary = aancf_program::run_model(model, p);
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/model/constraints.hpp>

#include <stdexcept>
#include <string>

#include "program_options.hpp"

struct falling_cable_model {
    static constexpr const char* name = "falling_cable";
    static constexpr const char* description = "the paper's falling-cable benchmark";

    std::string support = "clamped";  ///< clamped | pinned, the condition at x = 0

    void set_defaults(aancf_program::program_parameters& p) const { p.output.out = "out/falling_cable"; }

    void add_options(CLI::App& app) {
        app.add_option("--support", support, "condition at x = 0: clamped | pinned")->capture_default_str();
    }

    void validate(const aancf_program::program_parameters&) const {
        if (support != "clamped" && support != "pinned")
            aancf_program::reject_option("support", "clamped or pinned", support);
    }

    void to_json(nlohmann::json& parameters) const { parameters["support"] = support; }

    /// The cable on its initial mesh with gravity along -y and the support at node 0.
    template <class Element>
    aancf::cable_problem<Element> make_problem(const aancf_program::program_parameters& p) const {
        auto cable = aancf_program::make_cable<Element>(p);
        const std::size_t root_id = cable.mesh().node_at(0).id;
        if (support == "clamped")
            cable.add_constraint(aancf::clamped_node<double>(root_id, {0, 0}, {1, 0}));
        else
            cable.add_constraint(aancf::pinned_node<double>(root_id, {0, 0}));
        return cable;
    }

    /// Straight along +x, at rest.
    template <class Problem>
    aancf::dynamic_state<double> initial_state(const Problem& cable, const aancf_program::program_parameters&) const {
        aancf::dynamic_state<double> initial;
        initial.q = cable.straight_configuration({0, 0}, {1, 0});
        initial.q_dot.setZero(initial.q.size());
        return initial;
    }
};
