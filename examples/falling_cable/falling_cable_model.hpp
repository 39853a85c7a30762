#pragma once
/// @file falling_cable_model.hpp
/// The paper's benchmark (THEORY.md section 5) as a program model (examples/common/program.hpp): a cable
/// of 3 m, clamped (or pinned) at x = 0, released horizontally at rest under gravity. Its defaults are
/// the paper's values and THEORY.md's assumptions (section 5.2); its own options are --support and, in space,
/// the initial velocity (its table below).
///
/// The same model in space (a spatial Element) gives the spatial benchmarks of docs/SPATIAL.md section 4: S1, the
/// paper's cable (at rest: it stays in its plane); S2, clamped, damped, v_z(s) = V (s/L)^2 with V = 2 m/s
/// (initial_velocity_profile "quadratic"); S3, pinned, undamped, v_z(s) = V s/L with V = 1 m/s ("linear").
/// Both profiles are polynomials of degree <= 2 in s, so the cubic elements carry them exactly.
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

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "program_options.hpp"

struct falling_cable_model {
    static constexpr const char* name = "falling_cable";
    static constexpr const char* description = "the paper's falling-cable benchmark";
    static constexpr bool spatial = true;  ///< runs the spatial cable too (--dim 3: S1-S3 of docs/SPATIAL.md)

    std::string support = "clamped";  ///< clamped | pinned, the condition at x = 0
    /// In space: the initial velocity along z, v_z(s) = V (s/L)^2 ("quadratic") or V s/L ("linear").
    std::string initial_velocity_profile = "quadratic";
    double initial_velocity = 0;  ///< V [m/s] (in space; 0: released at rest)

    void set_defaults(aancf_program::program_parameters& p) const { p.output.out = "out/falling_cable"; }

    /// Its options, each declared once (option_table.hpp): --help, the checks, run.json, docs/PARAMETERS.md.
    static const aancf_program::option_table<falling_cable_model>& table() {
        static const aancf_program::option_table<falling_cable_model> options = [] {
            using m = falling_cable_model;
            aancf_program::option_table<m> t;
            t.add("support", "support", &m::support, "-", "condition at x = 0: clamped | pinned")
                .one_of({"clamped", "pinned"});
            t.add("initial-velocity-profile", "initial_velocity_profile", &m::initial_velocity_profile, "-",
                  "with --dim 3: v_z(s) = V (s/L)^2 (quadratic) or V s/L (linear)")
                .one_of({"quadratic", "linear"});
            const double inf = std::numeric_limits<double>::infinity();
            t.add("initial-velocity", "initial_velocity", &m::initial_velocity, "m/s",
                  "with --dim 3: V of the initial v_z(s) [m/s]")
                .range(-inf, inf, false, false, true, "finite")
                .documented_range("finite; 0 in the plane");
            return t;
        }();
        return options;
    }

    void add_options(CLI::App& app) { table().add_to(app, *this); }

    void validate(const aancf_program::program_parameters& p) const {
        table().validate(*this);
        if (p.cable.dim == 2 && initial_velocity != 0)
            aancf_program::reject_option("initial-velocity", "0 in the plane (the velocity is along z: give --dim 3)",
                                         aancf_program::format_number(initial_velocity));
    }

    void to_json(nlohmann::json& parameters) const {
        table().to_json(*this, parameters);
        if (parameters.value("dim", 2) != 3) {  // the planar run.json stays as it was: the support only
            parameters.erase("initial_velocity_profile");
            parameters.erase("initial_velocity");
        }
    }

    /// The cable on its initial mesh with gravity along -y and the support at node 0.
    template <class Element>
    aancf::cable_problem<Element> make_problem(const aancf_program::program_parameters& p) const {
        using problem_type = aancf::cable_problem<Element>;
        constexpr int dim = problem_type::dim;
        auto cable = aancf_program::make_cable<Element>(p);
        const std::size_t root_id = cable.mesh().node_at(0).id;
        const auto origin = problem_type::space_vector::Zero().eval();
        const auto along_x = problem_type::space_vector::Unit(0).eval();
        if (support == "clamped")
            cable.add_constraint(aancf::clamped_node<double, dim>(root_id, origin, along_x));
        else
            cable.add_constraint(aancf::pinned_node<double, dim>(root_id, origin));
        return cable;
    }

    /// Straight along +x, at rest (in space with the initial velocity profile along z).
    template <class Problem>
    aancf::dynamic_state<double> initial_state(const Problem& cable, const aancf_program::program_parameters&) const {
        aancf::dynamic_state<double> initial;
        initial.q = cable.straight_configuration(Problem::space_vector::Zero(), Problem::space_vector::Unit(0));
        initial.q_dot.setZero(initial.q.size());
        if constexpr (Problem::dim == 3) {
            const double L = cable.mesh().length(), V = initial_velocity;
            const bool quadratic = initial_velocity_profile == "quadratic";
            for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
                const double s = cable.mesh().node_at(j).s / L;  // v_z and its derivative d v_z / ds
                initial.q_dot(6 * static_cast<Eigen::Index>(j) + 2) = quadratic ? V * s * s : V * s;
                initial.q_dot(6 * static_cast<Eigen::Index>(j) + 5) = quadratic ? 2 * V * s / L : V / L;
            }
        }
        return initial;
    }
};
