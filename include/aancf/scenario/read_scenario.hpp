#pragma once
/// @file read_scenario.hpp
/// The scenario reader (docs/SCENARIOS.md documents every key with its unit, default and allowed values):
/// TOML text, read with toml++ into a checked `scenario` (scenario.hpp), before anything is computed or
/// written. Every error is a scenario_error "<file>:<line>: <key> ..." naming the key, its line and what it may
/// be; an unknown key is an error too, so that a misspelt key is never ignored. Opt-in: link aancf::scenario
/// (aancf + toml++).
///
///     #include <aancf/scenario/read_scenario.hpp>
///     aancf::scenarios::scenario s = aancf::scenarios::read_scenario_file("cantilever.toml");
///     s.analysis.type;     // "static" | "dynamic" | "modes"
///
/// Values are checked by their owners where the library has one: the section by aancf::cable_properties,
/// time functions by aancf::time_function's factories, the static options by aancf::static_options, the
/// adaptivity options by the mesh option table (aancf/options/mesh_options.hpp), whose messages name the
/// command-line option; they are translated here into the scenario's key and line.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "aancf/options/mesh_options.hpp"
#include "aancf/options/option_table.hpp"
#include "aancf/options/output_limits.hpp"
#include "aancf/scenario/scenario.hpp"
#include "aancf/scenario/option_sections.hpp"
#include "aancf/scenario/read_environment.hpp"
#include "aancf/scenario/toml_tables.hpp"

namespace aancf::scenarios {

namespace detail {

/// The positive, finite numbers and the non-negative, finite numbers, as the section's keys need them.
inline bool positive_finite(double v) { return std::isfinite(v) && v > 0; }
inline bool non_negative_finite(double v) { return std::isfinite(v) && v >= 0; }

/// cable.elements with cable.length, or cable.nodes (and then cable.length, if given, is their last).
inline void read_cable_mesh(table_reader& r, cable_spec& c) {
    const auto positive = positive_finite;
    if (r.has("elements") && r.has("nodes"))
        r.fail_message("nodes", "and cable.elements exclude each other: give one (line " +
                                    std::to_string(r.line_of("elements")) + ")");
    if (r.has("nodes")) {
        c.nodes = r.numbers("nodes", {});
        if (c.nodes.size() < 2)
            r.fail("nodes", "at least two material coordinates [m]", std::to_string(c.nodes.size()));
        if (c.nodes.front() != 0)
            r.fail("nodes", "material coordinates that start at 0", aancf::options::format_number(c.nodes.front()));
        for (std::size_t k = 1; k < c.nodes.size(); ++k)
            if (!(std::isfinite(c.nodes[k]) && c.nodes[k] > c.nodes[k - 1]))
                r.fail("nodes", "increasing and finite",
                       aancf::options::format_number(c.nodes[k]) + " after " +
                           aancf::options::format_number(c.nodes[k - 1]));
        if (c.nodes.size() > 100001) r.fail("nodes", "at most 100001 coordinates", std::to_string(c.nodes.size()));
        c.length =
            r.has("length") ? r.checked_number("length", 0, positive, "positive and finite (m)") : c.nodes.back();
        if (c.length != c.nodes.back())
            r.fail("length", "the last of cable.nodes (" + aancf::options::format_number(c.nodes.back()) + ")",
                   aancf::options::format_number(c.length));
    } else {
        c.length = r.required_number("length", "m, the reference length");
        if (!positive(c.length)) r.fail("length", "positive and finite (m)", aancf::options::format_number(c.length));
        c.elements = r.integer("elements", 0, 1, 100000);
        if (!r.has("elements")) r.fail_message("elements", "is required (or cable.nodes): the initial uniform mesh");
        // the uniform mesh's node coordinates are length x j / elements (line_mesh)
        if (!std::isfinite(c.length * c.elements))
            r.fail("length",
                   "small enough that length x cable.elements (" + std::to_string(c.elements) + ") is finite (m)",
                   aancf::options::format_number(c.length));
    }
}

/// cable.start, cable.direction (normalised) and cable.stretch.
inline void read_cable_placement(table_reader& r, cable_spec& c) {
    c.start = r.vector("start", {0, 0, 0}, c.dim);
    c.direction = r.vector("direction", {1, 0, 0}, c.dim);
    if (!(c.direction.norm() > 0))
        r.fail("direction", "a vector of positive length", c.dim == 3 ? "[0, 0, 0]" : "[0, 0]");
    c.direction.normalize();
    c.stretch = r.checked_number(
        "stretch", 0, [](double v) { return std::isfinite(v) && v > -1 && v < 1; },
        "in (-1, 1) (|r_x| - 1 of the initial configuration)");
}

/// The section's stiffnesses (EA, EI) and its area (0 if the keys give none) from (EA, EI[, A]), (E, d) or
/// (E, A, I).
struct section_stiffness {
    double EA = 0, EI = 0, area = 0;
};
inline section_stiffness read_section_stiffness(table_reader& r, bool resultants, bool material) {
    const auto positive = positive_finite;
    const auto non_negative = non_negative_finite;
    const double pi = 3.14159265358979323846;
    double EA = 0, EI = 0, area = 0;
    if (resultants) {
        EA = r.required_number("EA", "N, the axial stiffness");
        EI = r.required_number("EI", "N m^2, the bending stiffness (0: a pure cable)");
        if (r.has("A")) area = r.number("A", 0);
    } else if (material) {
        const double E = r.number("E", 0);
        if (!positive(E)) r.fail("E", "positive and finite (Pa)", aancf::options::format_number(E));
        if (r.has("d")) {
            const double d = r.number("d", 0);
            if (!positive(d)) r.fail("d", "positive and finite (m)", aancf::options::format_number(d));
            // the library's circular section (A = pi d^2/4, I = pi d^4/64), so that a scenario reproduces
            // the programs to the last bit
            const auto p = aancf::cable_properties<double>::circular(E, 1.0, d);
            EA = p.EA;
            EI = p.EI;
            area = pi * d * d / 4;
        } else if (r.has("A")) {
            area = r.number("A", 0);
            if (!positive(area)) r.fail("A", "positive and finite (m^2)", aancf::options::format_number(area));
            const double I = r.required_number("I", "m^4, the second moment of area (0: a pure cable)");
            if (!non_negative(I)) r.fail("I", "non-negative and finite (m^4)", aancf::options::format_number(I));
            EA = E * area;
            EI = E * I;
        } else {
            r.fail_message("E", "needs cable.d (a circular section) or cable.A and cable.I");
        }
    } else {
        throw scenario_error(r.file(), "cable.EA", r.line(),
                             "is required: the section as EA and EI, or E with d, or E with A and I");
    }
    return {EA, EI, area};
}

/// The mass per length: cable.rhoA, or cable.rho with the section's d or area.
inline double read_mass_per_length(table_reader& r, double area) {
    const auto positive = positive_finite;
    if (!r.has("d") && !r.has("A") && r.has("rho"))
        r.fail_message("rho", "needs cable.d or cable.A for the mass per length; or give cable.rhoA");
    if (!r.has("rhoA") && !r.has("rho"))
        throw scenario_error(r.file(), "cable.rhoA", r.line(),
                             "is required (kg/m; or cable.rho in kg/m^3 with d or A)");
    double rhoA = 0;
    if (r.has("rhoA")) {
        rhoA = r.number("rhoA", 0);
        if (!positive(rhoA)) r.fail("rhoA", "positive and finite (kg/m)", aancf::options::format_number(rhoA));
    } else {
        const double rho = r.number("rho", 0);
        if (!positive(rho)) r.fail("rho", "positive and finite (kg/m^3)", aancf::options::format_number(rho));
        if (r.has("d")) {
            const double d = r.number("d", 0);
            rhoA = aancf::cable_properties<double>::circular(1.0, rho, d).rhoA;
        } else {
            rhoA = rho * area;
        }
    }
    return rhoA;
}

/// The section's properties with the Kelvin-Voigt damping (cable.damping or damping_axial, damping_bending)
/// and, in space, the damping form.
inline void read_cable_properties(table_reader& r, cable_spec& c, const section_stiffness& stiffness, double rhoA) {
    const auto positive = positive_finite;
    const auto non_negative = non_negative_finite;
    const double EA = stiffness.EA, EI = stiffness.EI;
    if (!positive(EA)) r.fail("EA", "positive and finite (N)", aancf::options::format_number(EA));
    if (!non_negative(EI))
        r.fail("EI", "non-negative and finite (N m^2; 0: a pure cable)", aancf::options::format_number(EI));
    double axial = 0, bending = 0;
    if (r.has("damping") && (r.has("damping_axial") || r.has("damping_bending")))
        r.fail_message("damping", "sets both damping_axial and damping_bending: give it or them");
    const auto damping_ok = [](double v) { return std::isfinite(v) && v >= 0; };
    if (r.has("damping")) {
        axial = bending = r.checked_number("damping", 0, damping_ok, "non-negative and finite (s)");
    } else {
        axial = r.checked_number("damping_axial", 0, damping_ok, "non-negative and finite (s)");
        bending = r.checked_number("damping_bending", 0, damping_ok, "non-negative and finite (s)");
    }
    c.properties = aancf::cable_properties<double>::resultants(EA, EI, rhoA).with_damping(axial, bending);
    // in space, what the bending damping acts on (docs/SPATIAL.md section 2; in the plane both are one)
    for (const char* k : {"damping_form", "objective_damping_scale"})
        if (c.dim == 2 && r.has(k))
            r.fail_message(k, "is for a cable in space (cable.dim = 3): in the plane the damping forms are one");
    if (c.dim == 3) {
        c.properties = c.properties.with_damping_form(
            r.choice("damping_form", "objective", {"objective", "global-rate"}) == "global-rate"
                ? aancf::damping_form::global_rate
                : aancf::damping_form::objective);
        c.properties = c.properties.with_objective_damping_scale(r.checked_number(
            "objective_damping_scale", aancf::cable_properties<double>::default_objective_damping_scale, non_negative,
            "non-negative and finite (1/m)"));
    }
}

/// The section ([cable] keys EA, EI, E, d, A, I, rhoA, rho and the damping): a refusal of the library's
/// cable_properties becomes a scenario_error naming [cable].
inline void read_cable_section(table_reader& r, cable_spec& c) {
    // the section: (EA, EI, rhoA), (E, d), (E, A, I); the mass: rhoA, or rho with d or A
    const bool resultants = r.has("EA") || r.has("EI");
    const bool material = r.has("E");
    if (resultants && material)
        r.fail_message("E", "and cable.EA/EI exclude each other: give (EA, EI) or E with d or (A, I)");
    for (const char* k : {"d", "A", "I"})
        if (resultants && r.has(k))
            r.fail_message(k, std::string("belongs to a section (E, d) or (E, A, I); with EA and EI give rhoA (or "
                                          "rho with A or d) only"));
    if (r.has("d") && (r.has("A") || r.has("I")))
        r.fail_message("d", "and cable.A/I exclude each other: a circular section (d) or (A, I)");
    if (r.has("rhoA") && r.has("rho")) r.fail_message("rho", "and cable.rhoA exclude each other: give one");
    try {
        const section_stiffness k = read_section_stiffness(r, resultants, material);
        const double rhoA = read_mass_per_length(r, k.area);
        read_cable_properties(r, c, k, rhoA);
        if (r.has("d")) c.section_diameter = r.number("d", 0);  // checked positive with the section
    } catch (const std::invalid_argument& e) {
        if (dynamic_cast<const scenario_error*>(&e)) throw;
        throw scenario_error(r.file(), "[cable]", r.line(), std::string("section: ") + e.what());
    }
}

/// The strain measures and the Gauss points.
inline void read_cable_element(table_reader& r, cable_spec& c) {
    c.axial_strain = r.choice("axial_strain", "engineering", {"engineering", "green"});
    c.curvature = r.choice("curvature", "material", {"material", "geometric"});
    if (r.has("gauss")) {
        const auto g = r.numbers("gauss", {});
        const auto whole = [](double v) { return v >= 1 && v <= 10 && v == std::floor(v); };
        if (g.size() != 2 || !whole(g[0]) || !whole(g[1]))
            r.fail("gauss", "two whole numbers in [1, 10]: [axial, bending] Gauss points", describe(*r.get("gauss")));
        c.axial_points = static_cast<int>(g[0]);
        c.bending_points = static_cast<int>(g[1]);
    }
}

/// cable.initial_velocity: [v_x, v_y] or a table of rows [s, v_x, v_y] (in space [v_x, v_y, v_z],
/// [s, v_x, v_y, v_z]).
inline void read_initial_velocity(table_reader& r, cable_spec& c) {
    if (const toml::node* v = r.get("initial_velocity")) {
        const auto* a = v->as_array();
        const std::string allowed =
            c.dim == 3 ? "[v_x, v_y, v_z] (m/s) or rows [[s, v_x, v_y, v_z], ...] with s ascending in [0, length] "
                         "(cable.dim = 3)"
                       : "[v_x, v_y] (m/s) or rows [[s, v_x, v_y], ...] with s ascending in [0, length]";
        if (!a) r.fail("initial_velocity", allowed, describe(*v));
        const bool numbers =
            !a->empty() && std::all_of(a->begin(), a->end(), [](const toml::node& x) { return x.is_number(); });
        if (c.dim == 2 && a->size() == 2 && (*a)[0].is_number() && (*a)[1].is_number()) {
            c.initial_velocity = r.vector("initial_velocity", {0, 0, 0}, 2);
        } else if (c.dim == 3 && numbers) {
            c.initial_velocity = r.vector("initial_velocity", {0, 0, 0}, 3);
        } else {
            c.velocity_table = r.rows("initial_velocity", std::size_t(c.dim) + 1, allowed);
            for (std::size_t k = 0; k < c.velocity_table.size(); ++k) {
                const double s_k = c.velocity_table[k][0];
                if (s_k < 0 || s_k > c.length || (k > 0 && !(s_k > c.velocity_table[k - 1][0])))
                    r.fail("initial_velocity", allowed, describe(*v));
            }
            if (c.velocity_table.empty()) r.fail("initial_velocity", allowed, "[]");
        }
    }
}

/// [cable]: the dimension first (it gives every vector of the file its length), then the mesh, the
/// placement, the section, the element and the initial velocity.
inline void read_cable(table_reader& r, scenario& s) {
    auto& c = s.cable;
    r.finish({"dim",
              "length",
              "elements",
              "nodes",
              "start",
              "direction",
              "stretch",
              "EA",
              "EI",
              "E",
              "d",
              "A",
              "I",
              "rhoA",
              "rho",
              "damping",
              "damping_axial",
              "damping_bending",
              "damping_form",
              "objective_damping_scale",
              "axial_strain",
              "curvature",
              "gauss",
              "initial_velocity",
              "diameter_hydro",
              "drag_normal",
              "drag_axial",
              "added_mass_normal",
              "added_mass_axial",
              "initial_shape",
              "to"});
    if (const toml::node* n = r.get("dim")) {
        const auto i = n->as_integer();
        if (!i || (i->get() != 2 && i->get() != 3)) r.fail("dim", "2 (planar) or 3 (spatial)", describe(*n));
        c.dim = static_cast<int>(i->get());
    }
    read_cable_mesh(r, c);
    read_cable_placement(r, c);
    read_cable_section(r, c);
    read_cable_element(r, c);
    read_initial_velocity(r, c);
    read_cable_hydrodynamics(r, c);
}

/// A node's coordinate: x, y, slope_x, slope_y; in space (cable.dim = 3) also z, slope_z.
inline aancf::node_coordinate read_coordinate(table_reader& r, int dim) {
    const std::vector<std::string> planar{"x", "y", "slope_x", "slope_y"},
        spatial{"x", "y", "z", "slope_x", "slope_y", "slope_z"};
    return aancf::node_coordinate_from_string(r.choice("coordinate", "", dim == 3 ? spatial : planar), dim);
}

/// A winch support's keys (THEORY.md section 11.3): at an end, its rate (a number or a time function [m/s]), or the
/// tension it holds (a number or a time function [N]) with max_rate [m/s] and tension_tolerance (section 11.6);
/// min_length and element_length [m].
inline void read_winch(table_reader& r, const scenario& s, support_spec& out) {
    if (out.at.where != "start" && out.at.where != "end")
        r.fail("at", "\"start\" or \"end\" for a winch (it pays out at an end of the cable)",
               "\"" + out.at.where + "\"");
    if (r.has("tension") && r.has("rate"))
        r.fail_message("tension",
                       "cannot be given with rate: a winch pays out at a prescribed rate or holds a tension");
    if (r.has("tension")) {  // a constant-tension winch
        if (const toml::node* tension = r.get("tension"); tension && tension->is_table()) {
            out.tension = time_function_key(r, "tension");
        } else {
            const double T = r.required_number("tension", "N");
            if (!(std::isfinite(T) && T > 0))
                r.fail("tension", "positive and finite (N)", aancf::options::format_number(T));
            out.tension = aancf::time_function<double>::constant(T);
        }
        if (!r.has("max_rate"))
            r.fail_message("max_rate", "is required with tension: the winch's top speed either way (m/s)");
        out.max_rate = r.checked_number(
            "max_rate", 0.0, [](double v) { return v > 0 && std::isfinite(v); }, "positive and finite (m/s)");
        out.tension_tolerance = r.checked_number(
            "tension_tolerance", 1e-6, [](double v) { return v > 0 && v < 1; },
            "in (0, 1) (the relative error of the tension at a step's end)");
    } else {
        for (const char* key : {"max_rate", "tension_tolerance"})
            if (r.has(key)) r.fail_message(key, "is a constant-tension winch's: give it with tension");
        if (!r.has("rate")) r.fail_message("rate", "is required: the paid-out rate u(t) in m/s (negative reels in)");
        if (const toml::node* rate = r.get("rate"); rate && rate->is_table())
            out.rate = time_function_key(r, "rate");
        else
            out.rate = aancf::time_function<double>::constant(r.required_number("rate", "m/s"));
    }
    out.min_length = r.checked_number(
        "min_length", 0.0, [&](double v) { return v >= 0 && v < s.cable.length; }, "in [0, cable.length) (m)");
    out.element_length = r.checked_number(
        "element_length", 0.0, [](double v) { return v >= 0 && std::isfinite(v); },
        "non-negative and finite (m; 0: the element at the winch)");
}

/// A winch holds its end alone: no other support there (clamped, pinned, ...), no point load, one winch per cable.
inline void check_winches(const scenario& s, const std::string& file) {
    const auto index_of = [&](const node_reference& at) {
        if (at.where == "start") return std::size_t(0);
        if (at.where == "end") return s.cable.node_count() - 1;
        return static_cast<std::size_t>(std::stoul(at.where));
    };
    const support_spec* winch = nullptr;
    for (const auto& support : s.supports) {
        if (support.type != "winch") continue;
        if (winch) throw scenario_error(file, "support.type", support.line, "\"winch\": a cable has at most one winch");
        winch = &support;
    }
    if (!winch) return;
    const std::size_t node = index_of(winch->at);
    for (const auto& support : s.supports)
        if (&support != winch && index_of(support.at) == node)
            throw scenario_error(
                file, "support.type", support.line,
                "\"" + support.type + "\" at the " + winch->at.where +
                    " node, which the winch holds (its exit point): a winch end takes no other support");
    for (const auto& load : s.loads)
        if (load.type != "distributed" && index_of(load.at) == node)
            throw scenario_error(file, "load.at", load.line,
                                 "is the winch's node (" + winch->at.where +
                                     "): material passes through the exit, a point load there has no material point");
}

inline support_spec read_support(table_reader& r, const scenario& s) {
    support_spec out;
    out.line = r.line();
    out.type = r.choice("type", "", {"pinned", "clamped", "fixed", "prescribed", "slider", "winch"});
    std::vector<std::string> known{"at", "type"};
    if (out.type == "prescribed") known.insert(known.end(), {"coordinate", "value"});
    if (out.type == "slider") known.push_back("coordinate");
    if (out.type == "winch")
        known.insert(known.end(), {"rate", "tension", "max_rate", "tension_tolerance", "min_length", "element_length"});
    r.finish(known);
    out.at = read_node(r, "at", s.cable.node_count(), true);
    if (out.type == "winch") read_winch(r, s, out);
    if (out.type == "prescribed") {
        out.coordinate = read_coordinate(r, s.cable.dim);
        if (!r.has("value")) r.fail_message("value", "is required: the time function f(t) the coordinate moves by");
        out.motion = time_function_key(r, "value");
    } else if (out.type == "slider") {
        out.coordinate = read_coordinate(r, s.cable.dim);
    }
    return out;
}

inline load_spec read_load(table_reader& r, const scenario& s) {
    load_spec out;
    out.line = r.line();
    out.type = r.choice("type", "", {"point_force", "point_mass", "distributed"});
    std::vector<std::string> known{"type"};
    if (out.type == "point_force" || out.type == "point_mass") known.push_back("at");
    if (out.type == "point_force") known.insert(known.end(), {"force", "frame", "time"});
    if (out.type == "point_mass") known.push_back("mass");
    if (out.type == "distributed") known.insert(known.end(), {"intensity", "start", "end", "time"});
    r.finish(known);
    if (out.type == "point_force" || out.type == "point_mass") out.at = read_node(r, "at", s.cable.node_count(), true);
    if (out.type == "point_force") {
        const int dim = s.cable.dim;
        if (!r.has("force"))
            r.fail_message("force", dim == 3 ? "is required: [F_x, F_y, F_z] (N)"
                                             : "is required: [F_x, F_y] (N), or (f_t, f_n) for a follower force");
        if (dim == 2) out.force = r.vector("force", {0, 0, 0}, dim);
        out.frame = r.choice("frame", "dead", {"dead", "follower"});
        if (dim == 3 && out.frame == "follower")
            r.fail_message("frame",
                           "\"follower\" is planar only (cable.dim = 3): (f_t, f_n) act along the tangent and "
                           "the normal, and the spatial cable has no normal frame (no torsion); give the "
                           "force as \"dead\", [F_x, F_y, F_z] in the fixed axes");
        if (dim == 3) out.force = r.vector("force", {0, 0, 0}, dim);
        out.time = time_function_key(r, "time");
    } else if (out.type == "point_mass") {
        out.mass = r.required_number("mass", "kg");
        if (!(std::isfinite(out.mass) && out.mass > 0))
            r.fail("mass", "positive and finite (kg)", aancf::options::format_number(out.mass));
    } else {
        if (!r.has("intensity"))
            r.fail_message("intensity", s.cable.dim == 3 ? "is required: [w_x, w_y, w_z] (N/m per reference length)"
                                                         : "is required: [w_x, w_y] (N/m per reference length)");
        out.intensity = r.vector("intensity", {0, 0, 0}, s.cable.dim);
        out.start = r.checked_number(
            "start", 0, [&](double v) { return std::isfinite(v) && v >= 0 && v < s.cable.length; },
            "in [0, cable.length) (m)");
        out.end = r.checked_number(
            "end", s.cable.length, [&](double v) { return v > out.start && v <= s.cable.length; },
            "in (start, cable.length] (m)");
        out.time = time_function_key(r, "time");
    }
    return out;
}

/// [analysis] time_tolerance, dt_min, dt_max: the error-controlled step; dt_min and dt_max only with it, and
/// dt_min <= dt <= dt_max.
inline void read_step_control(table_reader& r, analysis_spec& a) {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    const auto format = [](double v) { return aancf::options::format_number(v); };
    if (r.has("time_tolerance")) {
        a.time_tolerance = r.required_number("time_tolerance", "m/s, the position error of a second in time");
        if (!positive(a.time_tolerance))
            r.fail("time_tolerance", "positive and finite (m/s)", format(a.time_tolerance));
    }
    for (const char* key : {"dt_min", "dt_max"})
        if (r.has(key) && !r.has("time_tolerance"))
            r.fail_message(key,
                           "is for an error-controlled step: give time_tolerance too (with fixed steps of dt it "
                           "means nothing)");
    a.dt_min = r.checked_number(
        "dt_min", 0.0, [](double v) { return std::isfinite(v) && v >= 0; }, "non-negative and finite (s)");
    a.dt_max = r.checked_number(
        "dt_max", std::numeric_limits<double>::infinity(), [](double v) { return v > 0; }, "positive (s)");
    if (a.dt_min > a.dt_max) r.fail("dt_min", "at most analysis.dt_max (" + format(a.dt_max) + " s)", format(a.dt_min));
    if (a.time_tolerance > 0 && a.dt > a.dt_max)
        r.fail("dt", "at most analysis.dt_max (" + format(a.dt_max) + " s) with time_tolerance (dt: the first step)",
               format(a.dt));
    if (a.time_tolerance > 0 && a.dt < a.dt_min)
        r.fail("dt", "at least analysis.dt_min (" + format(a.dt_min) + " s) with time_tolerance (dt: the first step)",
               format(a.dt));
}

inline void read_analysis(table_reader& r, scenario& s) {
    auto& a = s.analysis;
    a.type = r.choice("type", "", {"static", "dynamic", "modes"});
    std::vector<std::string> known{"type"};
    if (a.type == "dynamic") {
        known.insert(known.end(), {"t_end", "dt", "alpha", "output_every", "newton", "start_from_static",
                                   "time_tolerance", "dt_min", "dt_max"});
        a.start_from_static = r.boolean("start_from_static", false);
    }
    if (a.type == "modes") {
        known.insert(known.end(), {"count", "about"});
        a.about = r.choice("about", "reference", {"reference", "static"});
    }
    // the static solver's options: of a static analysis, and of the equilibrium a dynamic one starts from or
    // the modes are taken about
    const bool statics = a.type == "static" || a.start_from_static || a.about == "static";
    if (statics) known.insert(known.end(), {"load_steps", "tolerance", "max_iterations", "min_increment"});
    r.finish(known);
    if (statics) {
        a.statics.load_steps = r.integer("load_steps", 1, 1, 1000000);
        a.statics.tolerance = r.checked_number(
            "tolerance", 1e-10, [](double v) { return std::isfinite(v) && v > 0; }, "positive and finite (relative)");
        a.statics.max_iterations = r.integer("max_iterations", 50, 1, 100000);
        a.statics.min_increment = r.checked_number(
            "min_increment", 1e-6, [](double v) { return std::isfinite(v) && v > 0 && v <= 1; }, "in (0, 1]");
    }
    if (a.type == "dynamic") {
        const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
        a.t_end = r.required_number("t_end", "s, the end time");
        if (!positive(a.t_end)) r.fail("t_end", "positive and finite (s)", aancf::options::format_number(a.t_end));
        a.dt = r.required_number("dt", "s, the time step");
        if (!positive(a.dt)) r.fail("dt", "positive and finite (s)", aancf::options::format_number(a.dt));
        a.alpha = r.checked_number(
            "alpha", -0.1, [](double v) { return std::isfinite(v) && v >= -1.0 / 3 && v <= 0; }, "in [-1/3, 0]");
        a.output_every = r.checked_number("output_every", 0.01, positive, "positive and finite (s)");
        a.newton = r.choice("newton", "modified", {"modified", "full"});
        read_step_control(r, a);
    }
    if (a.type == "modes") a.count = r.integer("count", 3, 1, 100000);
    try {
        a.statics.validate();
    } catch (const std::invalid_argument& e) {
        throw scenario_error(r.file(), "[analysis]", r.line(), e.what());
    }
}

inline void read_adaptivity(table_reader& r, scenario& s) {
    auto& m = s.mesh;
    const auto options = aancf::options::mesh_options::table().bind(m);
    std::vector<std::string> known;
    for (const auto& b : options) known.push_back(b.key);
    const bool statics = s.analysis.type == "static";
    if (statics) known.push_back("max_cycles");
    r.finish(known);
    if (s.analysis.type == "modes")
        throw scenario_error(r.file(), "[adaptivity]", r.line(),
                             "is for static and dynamic analyses (a modal analysis takes the cable's mesh)");
    s.adaptive = true;
    if (statics) {
        // adaptive statics: an error estimate and its tolerance (adaptive_static.hpp); the bending angle
        // is no error estimate
        m.estimator = "recovery";
        m.marker = "tolerance";
        m.norm = "displacement";
        s.max_cycles = r.integer("max_cycles", 10, 1, 1000);
    }
    s.adaptivity_line = r.line();
    m.mesh = "adaptive";
    m.elements = static_cast<int>(s.cable.node_count() - 1);
    read_bound_options(r, options);
    if (statics && m.estimator == "bending-angle")
        r.fail("estimator",
               "\"recovery\" or \"curvature-jump\" in a static analysis (an error estimate for the "
               "tolerance)",
               "\"bending-angle\"");
    if (statics && r.has("preset")) r.fail_message("preset", "is for dynamic analyses");
    // the dt of the preset: the dynamic analysis' step (statics: none, the preset's dwell and look-ahead
    // are in steps of the dynamic run)
    const double dt = s.analysis.type == "dynamic" ? s.analysis.dt : 1.0;
    // the recommended preset sets the time tolerance too (docs/ADAPTIVITY.md), unless [analysis] gives it
    if (m.preset == "recommended" && s.analysis.type == "dynamic" && !(s.analysis.time_tolerance > 0))
        s.analysis.time_tolerance = aancf::options::recommended_time_tolerance(m.tolerance, s.cable.length);
    // the preset fills the options the scenario does not give; the mesh is always given (adaptive)
    aancf::options::apply_preset(
        m, dt,
        [&](const char* option) {
            const std::string name(option + 2);
            for (const auto& b : options)
                if (name == b.option) return r.has(b.key);
            return name == "mesh";
        },
        s.analysis.time_tolerance > 0);
    check_bound_options(r, "adaptivity", options,
                        [&](const aancf::options::option_spelling& spell) { m.validate(spell); });
}

inline void read_output(table_reader& r, scenario& s) {
    r.finish({"vtk_every", "snapshots", "probes", "samples", "sensors", "envelope"});
    auto& o = s.output;
    o.vtk_every = r.checked_number(
        "vtk_every", 0, [](double v) { return std::isfinite(v) && v >= 0; }, "non-negative and finite (s; 0: no VTK)");
    o.snapshots = r.numbers("snapshots", {});
    for (double t : o.snapshots)
        if (!(std::isfinite(t) && t >= 0 && (s.analysis.type != "dynamic" || t <= s.analysis.t_end)))
            r.fail("snapshots", "times in [0, analysis.t_end] (s)", aancf::options::format_number(t));
    // material coordinates on the cable, at most max_probes of them
    const auto material_points = [&](const char* key) {
        const std::vector<double> points = r.numbers(key, {});
        if (points.size() > aancf::options::max_probes)
            r.fail(key, "at most " + std::to_string(aancf::options::max_probes) + " material coordinates",
                   std::to_string(points.size()));
        for (double p : points)
            if (!(std::isfinite(p) && p >= 0 && p <= s.cable.length))
                r.fail(key, "material coordinates in [0, cable.length] (m)", aancf::options::format_number(p));
        return points;
    };
    o.probes = material_points("probes");
    o.samples = r.integer("samples", 16, 2, aancf::options::max_curvature_samples);
    if (r.has("sensors") && s.analysis.type == "modes")
        r.fail_message("sensors", "is for static and dynamic analyses (a modal analysis writes modes.csv)");
    o.sensors = material_points("sensors");
    o.envelope = r.integer("envelope", 0, 2, 1000000);
    if (r.has("envelope") && s.analysis.type != "dynamic")
        r.fail_message("envelope", "is for dynamic analyses (the range over the output times)");
}

}  // namespace detail

/// Checks a parsed scenario (a file's table, possibly with overrides: scenario_overrides.hpp); `file` names it in
/// messages. Throws scenario_error.
inline scenario read_scenario_table(const toml::table& root, const std::string& file) {
    scenario s;
    s.file = file;
    detail::table_reader top(root, "", file);
    top.finish(
        {"cable", "gravity", "water", "seabed", "obstacle", "support", "load", "analysis", "adaptivity", "output"});
    const auto table = [&](const char* key, bool required) -> const toml::table* {
        const toml::node* n = top.get(key);
        if (!n) {
            if (required) throw scenario_error(file, std::string("[") + key + "]", 0, "is required");
            return nullptr;
        }
        if (!n->is_table()) top.fail(key, "a table [" + std::string(key) + "]", detail::describe(*n));
        return n->as_table();
    };
    const auto array_of_tables = [&](const char* key) {
        std::vector<const toml::table*> out;
        const toml::node* n = top.get(key);
        if (!n) return out;
        const auto* a = n->as_array();
        if (!a || !a->is_array_of_tables()) top.fail(key, "tables [[" + std::string(key) + "]]", detail::describe(*n));
        for (const auto& item : *a) out.push_back(item.as_table());
        return out;
    };

    {
        detail::table_reader r(*table("cable", true), "cable", file);
        detail::read_cable(r, s);
    }
    s.gravity = top.vector("gravity", {0, 0, 0}, s.cable.dim);  // after [cable]: its dim gives the length
    if (const auto* t = table("water", false)) {
        detail::table_reader r(*t, "water", file);
        detail::read_water(r, s);
    }
    if (const auto* t = table("seabed", false)) {
        detail::table_reader r(*t, "seabed", file);
        detail::read_seabed(r, s);
    }
    for (const auto* t : array_of_tables("obstacle")) {
        detail::table_reader r(*t, "obstacle", file);
        s.obstacles.push_back(detail::read_obstacle(r, s));
    }
    detail::check_environment(top, s);
    {
        detail::table_reader r(*table("analysis", true), "analysis", file);
        detail::read_analysis(r, s);
    }
    for (const auto* t : array_of_tables("support")) {
        detail::table_reader r(*t, "support", file);
        s.supports.push_back(detail::read_support(r, s));
    }
    for (const auto* t : array_of_tables("load")) {
        detail::table_reader r(*t, "load", file);
        s.loads.push_back(detail::read_load(r, s));
    }
    detail::check_winches(s, file);
    if (const auto* t = table("adaptivity", false)) {
        detail::table_reader r(*t, "adaptivity", file);
        detail::read_adaptivity(r, s);
    } else {
        s.mesh.elements = static_cast<int>(s.cable.node_count() - 1);
    }
    if (const auto* t = table("output", false)) {
        detail::table_reader r(*t, "output", file);
        detail::read_output(r, s);
    }
    return s;
}

/// Reads and checks a scenario from its text; `file` names it in messages. Throws scenario_error.
inline scenario read_scenario(std::string_view text, const std::string& file) {
    return read_scenario_table(detail::parse_toml(text, file), file);
}

/// Reads and checks the scenario file at `path` (named so in messages). Throws scenario_error, also for a
/// folder or a file that cannot be read.
inline scenario read_scenario_file(const std::string& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) throw scenario_error(path, "is a directory, not a scenario file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw scenario_error(path, "cannot be read");
    std::stringstream text;
    text << in.rdbuf();
    return read_scenario(text.str(), path);
}

}  // namespace aancf::scenarios
