#pragma once
/// @file taut_pulse_model.hpp
/// A transverse pulse on a taut cable (the accuracy-per-cost benchmark's second case) as a program
/// model (examples/common/program.hpp): a localised feature that travels, where no fixed mesh suits.
///
/// The cable: unstretched length L = 3 m, E = 2e9 Pa, d = 0.01 m, rho = 7800 kg/m^3, Kelvin-Voigt
/// C = 1e-3 s, no gravity, engineering axial strain (so that the tension of the stretch eps0 is exactly
/// EA eps0). Pre-stretched by eps0 = 1e-3: the node at material coordinate s is at x = s (1 + eps0),
/// slope (1 + eps0, 0), at rest (uniform tension T = EA eps0 = 157 N). The right end is pinned at
/// (L (1 + eps0), 0); the left end is prescribed, x = 0 and
///     y(t) = a sin^2(pi t / tau) for t <= tau, y = 0 afterwards   (a = 0.05 m, tau = 0.02 s),
/// y'' = 2 a (pi / tau)^2 cos(2 pi t / tau) for t <= tau; its slope is free. A small pulse travels at the
/// wave speed c = sqrt(T / (rho A)) = sqrt(E eps0 / rho) = 16.0 m/s; the default pulse is not small (its
/// slope reaches a pi / (c tau) = 0.5, the extra length it needs raises the tension several times) and
/// travels faster, reaching the right end at about 0.11 s.
///
///     taut_pulse --mesh adaptive --elements 12 --t-end 0.1 --probes 0.75,1.5,2.25 --out out/pulse
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/model/constraints.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "program_options.hpp"

struct taut_pulse_model {
    static constexpr const char* name = "taut_pulse";
    static constexpr const char* description = "a transverse pulse travelling on a pre-stretched cable";

    double prestretch = 1e-3;       ///< eps0, the uniform axial strain of the initial state [-]
    double pulse_amplitude = 0.05;  ///< a, the largest lateral displacement of the left end [m]
    double pulse_duration = 0.02;   ///< tau, the duration of the left end's motion [s]

    void set_defaults(aancf_program::program_parameters& p) const {
        p.mesh.elements = 12;
        p.integrator.t_end = 0.1;
        p.integrator.dt = 2.5e-5;
        p.cable.damping = 1e-3;
        p.cable.gravity = 0;
        p.cable.axial_strain = "engineering";
        p.output.output_every = 5e-4;
        p.output.snapshots = {0.025, 0.05, 0.075, 0.1};
        p.output.probes = {0.75, 1.5, 2.25};
        p.output.out = "out/taut_pulse";
    }

    /// Its options, each declared once (option_table.hpp): --help, the checks, run.json, docs/PARAMETERS.md.
    static const aancf_program::option_table<taut_pulse_model>& table() {
        static const aancf_program::option_table<taut_pulse_model> options = [] {
            using m = taut_pulse_model;
            aancf_program::option_table<m> t;
            t.add("prestretch", "prestretch", &m::prestretch, "-", "initial uniform axial strain eps0 [-]")
                .range(0, 1, false, true, true, "in [0, 1)");
            const double inf = std::numeric_limits<double>::infinity();
            t.add("pulse-amplitude", "pulse_amplitude", &m::pulse_amplitude, "m",
                  "largest lateral displacement of the left end [m]")
                .range(-inf, inf, false, false, true, "finite")
                .documented_range("finite");
            t.add("pulse-duration", "pulse_duration", &m::pulse_duration, "s",
                  "duration of the left end's sin^2 motion [s]")
                .positive();
            return t;
        }();
        return options;
    }

    void add_options(CLI::App& app) { table().add_to(app, *this); }
    void validate(const aancf_program::program_parameters&) const { table().validate(*this); }
    void to_json(nlohmann::json& parameters) const { table().to_json(*this, parameters); }

    /// The lateral position of the left end y(t) [m] and its acceleration y''(t) [m/s^2].
    double left_end_y(double t) const {
        if (t > pulse_duration) return 0;
        const double s = std::sin(pi * t / pulse_duration);
        return pulse_amplitude * s * s;
    }
    double left_end_y_acceleration(double t) const {
        if (t > pulse_duration) return 0;
        const double w = pi / pulse_duration;
        return 2 * pulse_amplitude * w * w * std::cos(2 * w * t);
    }

    /// The cable on its initial mesh, without gravity, the left end prescribed and the right end pinned.
    template <class Element>
    aancf::cable_problem<Element> make_problem(const aancf_program::program_parameters& p) const {
        auto cable = aancf_program::make_cable<Element>(p);
        const double length = p.cable.length;
        const auto& mesh = cable.mesh();
        const taut_pulse_model model = *this;
        cable.add_constraint(aancf::prescribed_node<double>(
            mesh.node_at(0).id, [model](double t) { return Eigen::Vector2d(0, model.left_end_y(t)); },
            [model](double t) { return Eigen::Vector2d(0, model.left_end_y_acceleration(t)); }));
        cable.add_constraint(
            aancf::pinned_node<double>(mesh.node_at(mesh.node_count() - 1).id, {length * (1 + prestretch), 0}));
        return cable;
    }

    /// Stretched uniformly by eps0 along +x, at rest.
    template <class Problem>
    aancf::dynamic_state<double> initial_state(const Problem& cable, const aancf_program::program_parameters&) const {
        const auto& mesh = cable.mesh();
        aancf::dynamic_state<double> initial;
        initial.q.setZero(cable.dofs());
        for (std::size_t j = 0; j < mesh.node_count(); ++j) {
            initial.q(4 * j) = mesh.node_at(j).s * (1 + prestretch);
            initial.q(4 * j + 2) = 1 + prestretch;
        }
        initial.q_dot.setZero(initial.q.size());
        return initial;
    }

private:
    static constexpr double pi = 3.14159265358979323846;
};
