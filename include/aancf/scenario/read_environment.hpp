#pragma once
/// @file read_environment.hpp
/// The scenario's water, seabed and obstacles (docs/SCENARIOS.md, "Water and seabed", "Obstacles"; THEORY.md
/// sections 10 and 11): the [water], [seabed] and [[obstacle]] tables, the cable's hydrodynamic keys and initial
/// shape, and the checks that join them (gravity defines up, a hydrodynamic diameter, a bed below the surface).
/// Internal to read_scenario.hpp.
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "aancf/options/option_table.hpp"
#include "aancf/scenario/initial_shape.hpp"
#include "aancf/scenario/scenario.hpp"
#include "aancf/scenario/toml_tables.hpp"

namespace aancf::scenarios::detail {

/// The rows of initial_shape = [[s, x, y], ...] (in space [s, x, y, z]): 2 to 100000 rows of finite numbers, s
/// strictly ascending from 0 to the cable's length (to 1e-12 of it, as spline_nodal_coordinates takes them).
inline void read_shape_rows(table_reader& r, cable_spec& c, const toml::array& rows) {
    const std::size_t columns = std::size_t(c.dim) + 1, most = 100000;
    const std::string row_form = c.dim == 3 ? "[s, x, y, z]" : "[s, x, y]";
    const auto number = aancf::options::format_number;
    if (rows.size() < 2 || rows.size() > most)
        r.fail_message("initial_shape", "must have 2 to " + std::to_string(most) + " rows " + row_form +
                                            " (s from 0 to the cable's length), got " + std::to_string(rows.size()));
    const auto one_line = [](const toml::node& row) {  // a row as written, on one line
        const auto* cells = row.as_array();
        if (!cells) return describe(row);
        std::string text = "[";
        for (std::size_t i = 0; i < cells->size(); ++i) text += (i ? ", " : "") + describe((*cells)[i]);
        return text + "]";
    };
    c.shape_rows.clear();
    c.shape_rows.reserve(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const std::string which = "row " + std::to_string(k + 1) + " of " + std::to_string(rows.size());
        const auto* cells = rows[k].as_array();
        std::array<double, 4> values{};
        bool ok = cells && cells->size() == columns;
        for (std::size_t i = 0; ok && i < columns; ++i) {
            const auto& cell = (*cells)[i];
            if (auto integer = cell.as_integer())
                values[i] = static_cast<double>(integer->get());
            else if (auto floating = cell.as_floating_point())
                values[i] = floating->get();
            else
                ok = false;
            ok = ok && std::isfinite(values[i]);
        }
        if (!ok)
            r.fail_message(
                "initial_shape",
                which + " must be " + std::to_string(columns) + " finite numbers " + row_form +
                    " (m; cable.dim = " + std::to_string(c.dim) + "), got " + one_line(rows[k]) +
                    (c.dim == 2 && cells && cells->size() == 4 ? " (set cable.dim = 3 for a cable in space)" : ""));
        if (k > 0 && !(values[0] > c.shape_rows.back()[0]))
            r.fail_message("initial_shape", which + ": s must be ascending, got " + number(values[0]) + " m after " +
                                                number(c.shape_rows.back()[0]) + " m");
        c.shape_rows.push_back(values);
    }
    const double tolerance = 1e-12 * c.length, first = c.shape_rows.front()[0], last = c.shape_rows.back()[0];
    if (!(std::abs(first) <= tolerance))
        r.fail_message("initial_shape", "the first row's s must be 0 (the cable's start), got " + number(first) + " m");
    if (!(std::abs(last - c.length) <= tolerance))
        r.fail_message("initial_shape", "the last row's s must be the cable's length, " + number(c.length) +
                                            " m, got " + number(last) + " m");
}

/// [cable] initial_shape: "straight" (default), "catenary" (with `to`, the end point) or rows [[s, x, y], ...]
/// (in space [s, x, y, z]) that the cable starts on the cubic spline through (read_shape_rows; no `to`, and no
/// `stretch`: the rows give the stretch).
inline void read_initial_shape(table_reader& r, cable_spec& c) {
    const toml::node* n = r.get("initial_shape");
    if (n && n->is_array()) {
        c.initial_shape = "rows";
        read_shape_rows(r, c, *n->as_array());
        if (r.has("stretch"))
            r.fail_message("stretch",
                           "is for the straight start: with initial_shape rows the stretch |r_x| - 1 is "
                           "the rows' own");
    } else if (n && !(n->is_string() && (n->as_string()->get() == "straight" || n->as_string()->get() == "catenary"))) {
        r.fail("initial_shape",
               std::string("\"straight\", \"catenary\" or rows ") +
                   (c.dim == 3 ? "[[s, x, y, z], ...]" : "[[s, x, y], ...]"),
               n->is_string() ? "\"" + n->as_string()->get() + "\"" : describe(*n));
    } else {
        c.initial_shape = n ? n->as_string()->get() : std::string("straight");
    }
    if (c.initial_shape == "catenary") {
        if (!r.has("to")) r.fail_message("to", "is required with initial_shape = \"catenary\": the end point (m)");
        c.to = r.vector("to", {0, 0, 0}, c.dim);
    } else if (r.has("to")) {
        r.fail_message("to", "is for initial_shape = \"catenary\" (the end point of the catenary)");
    }
}

/// [cable] diameter_hydro, drag_normal, drag_axial, added_mass_normal, added_mass_axial.
inline void read_cable_hydrodynamics(table_reader& r, cable_spec& c) {
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
    c.diameter_hydro =
        r.has("diameter_hydro")
            ? r.checked_number(
                  "diameter_hydro", 0, [](double v) { return std::isfinite(v) && v > 0; }, "positive and finite (m)")
            : c.section_diameter;
    c.drag_normal = r.checked_number("drag_normal", 0, non_negative, "non-negative and finite (C_dn, on d_h)");
    c.drag_axial = r.checked_number("drag_axial", 0, non_negative, "non-negative and finite (C_dt, on pi d_h)");
    c.added_mass_normal = r.checked_number("added_mass_normal", 0, non_negative, "non-negative and finite (C_an)");
    c.added_mass_axial = r.checked_number("added_mass_axial", 0, non_negative, "non-negative and finite (C_at)");
    read_initial_shape(r, c);
}

/// [water]: density, surface, current (uniform [u_x, u_y(, u_z)] or rows [[height, u_x, u_y(, u_z)], ...] with
/// the heights ascending).
inline void read_water(table_reader& r, scenario& s) {
    r.finish({"density", "surface", "current"});
    auto& w = s.water;
    w.given = true;
    w.line = r.line();
    w.density = r.checked_number(
        "density", 1025, [](double v) { return std::isfinite(v) && v > 0; }, "positive and finite (kg/m^3)");
    w.surface = r.checked_number(
        "surface", 0, [](double v) { return std::isfinite(v); }, "finite (m, the height of the free surface)");
    const toml::node* n = r.get("current");
    if (!n) return;
    const int dim = s.cable.dim;
    const std::string allowed =
        dim == 3 ? "[u_x, u_y, u_z] (m/s) or rows [[height, u_x, u_y, u_z], ...] with the heights ascending"
                 : "[u_x, u_y] (m/s) or rows [[height, u_x, u_y], ...] with the heights ascending";
    const auto* a = n->as_array();
    if (a && !a->empty() && (*a)[0].is_number()) {
        w.current = r.vector("current", {0, 0, 0}, dim);
        return;
    }
    w.current_table = r.rows("current", std::size_t(dim) + 1, allowed);
    if (w.current_table.empty()) r.fail("current", allowed, "[]");
    for (std::size_t k = 1; k < w.current_table.size(); ++k)
        if (!(w.current_table[k][0] > w.current_table[k - 1][0])) r.fail("current", allowed, describe(*n));
}

/// [seabed]: height, stiffness, damping, friction (or friction_axial and friction_lateral), friction_velocity.
inline void read_seabed(table_reader& r, scenario& s) {
    r.finish({"height", "stiffness", "damping", "friction", "friction_axial", "friction_lateral", "friction_velocity"});
    auto& b = s.seabed;
    b.given = true;
    b.line = r.line();
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    b.height = r.required_number("height", "m, the height of the bed");
    if (!std::isfinite(b.height)) r.fail("height", "finite (m)", aancf::options::format_number(b.height));
    b.stiffness = r.required_number("stiffness", "Pa/m, the bed's stiffness per unit penetration and diameter");
    if (!positive(b.stiffness))
        r.fail("stiffness", "positive and finite (Pa/m)", aancf::options::format_number(b.stiffness));
    b.damping = r.checked_number("damping", 0, non_negative, "non-negative and finite (Pa s/m)");
    if (r.has("friction") && (r.has("friction_axial") || r.has("friction_lateral")))
        r.fail_message("friction", "sets both friction_axial and friction_lateral: give it or them");
    if (r.has("friction")) {
        b.friction_axial = b.friction_lateral =
            r.checked_number("friction", 0, non_negative, "non-negative and finite (mu)");
    } else {
        b.friction_axial = r.checked_number("friction_axial", 0, non_negative, "non-negative and finite (mu_a)");
        b.friction_lateral = r.checked_number("friction_lateral", 0, non_negative, "non-negative and finite (mu_l)");
    }
    b.friction_velocity = r.checked_number("friction_velocity", 0.01, positive, "positive and finite (m/s, v_s)");
}

/// A number or a time function table at `key` of an [[obstacle]] (an obstacle's centre coordinate or its angular
/// velocity): a number is the constant function.
inline aancf::time_function<double> number_or_time_function(table_reader& r, const std::string& key,
                                                            const std::string& meaning) {
    const toml::node* n = r.get(key);
    if (n && n->is_table()) return read_time_function(*n->as_table(), r.key_name(key), r.file());
    if (n && !n->is_number())
        r.fail(key, "a number or a time function { type = \"...\", ... } (" + meaning + ")", describe(*n));
    const double v = r.number(key, 0);
    if (!std::isfinite(v)) r.fail(key, "finite (" + meaning + ")", aancf::options::format_number(v));
    return aancf::time_function<double>::constant(v);
}

/// [[obstacle]] center: [x, y] (in space [x, y, z]), or a motion { x = ..., y = ...(, z = ...) } whose
/// coordinates are numbers or time functions of the centre's position (m).
inline void read_obstacle_center(table_reader& r, obstacle_spec& o, int dim) {
    const toml::node* n = r.get("center");
    if (!n)
        r.fail_message("center", dim == 3 ? "is required: [x, y, z] (m) or a motion { x = ..., y = ..., z = ... }"
                                          : "is required: [x, y] (m) or a motion { x = ..., y = ... }");
    if (!n->is_table()) {
        const Eigen::Vector3d c = r.vector("center", {0, 0, 0}, dim);
        for (int i = 0; i < 3; ++i) o.center[std::size_t(i)] = aancf::time_function<double>::constant(c(i));
        return;
    }
    table_reader motion(*n->as_table(), r.key_name("center"), r.file());
    const std::vector<std::string> axes =
        dim == 3 ? std::vector<std::string>{"x", "y", "z"} : std::vector<std::string>{"x", "y"};
    motion.finish(axes);
    for (std::size_t i = 0; i < axes.size(); ++i) {
        if (!motion.has(axes[i]))
            motion.fail_message(axes[i],
                                "is required: the centre's " + axes[i] + "(t), a number or a time function (m)");
        o.center[i] = number_or_time_function(motion, axes[i], "m");
    }
}

/// [[obstacle]]: type ("circle" in the plane, "cylinder" in space with axis), center, radius, stiffness, damping,
/// friction, friction_velocity, angular_velocity.
inline obstacle_spec read_obstacle(table_reader& r, const scenario& s) {
    r.finish({"type", "center", "radius", "stiffness", "damping", "friction", "friction_velocity", "angular_velocity",
              "axis"});
    obstacle_spec o;
    o.line = r.line();
    const int dim = s.cable.dim;
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    o.type = r.choice("type", "", {"circle", "cylinder"});
    if (dim == 2 && o.type == "cylinder")
        r.fail("type", "\"circle\" in the plane (a cylinder is for a cable in space, cable.dim = 3)", "\"cylinder\"");
    if (dim == 3 && o.type == "circle")
        r.fail("type", "\"cylinder\" in space (cable.dim = 3; with its axis)", "\"circle\"");
    if (dim == 3) {
        if (!r.has("axis"))
            r.fail_message("axis", "is required with type = \"cylinder\": [a_x, a_y, a_z], its direction");
        o.axis = r.vector("axis", {0, 0, 1}, 3);
        if (!(o.axis.norm() > 0)) r.fail("axis", "a vector of positive length", "[0, 0, 0]");
        o.axis.normalize();
    } else if (r.has("axis")) {
        r.fail_message("axis", "is for a cylinder in space (cable.dim = 3): the circle's axis is z");
    }
    read_obstacle_center(r, o, dim);
    o.radius = r.required_number("radius", "m, the circle's radius");
    if (!positive(o.radius)) r.fail("radius", "positive and finite (m)", aancf::options::format_number(o.radius));
    o.stiffness = r.required_number("stiffness", "Pa/m, the surface's stiffness per unit penetration and diameter");
    if (!positive(o.stiffness))
        r.fail("stiffness", "positive and finite (Pa/m)", aancf::options::format_number(o.stiffness));
    o.damping = r.checked_number("damping", 0, non_negative, "non-negative and finite (Pa s/m)");
    o.friction = r.checked_number("friction", 0, non_negative, "non-negative and finite (mu)");
    o.friction_velocity = r.checked_number("friction_velocity", 1e-3, positive, "positive and finite (m/s, v_s)");
    o.angular_velocity = number_or_time_function(r, "angular_velocity", "rad/s");
    return o;
}

/// What joins the tables: gravity defines up for water and bed; they and the obstacles need the hydrodynamic
/// diameter; the cable's fluid coefficients need water; the bed lies below the surface.
inline void check_environment(table_reader& top, const scenario& s) {
    const auto& c = s.cable;
    const std::string& file = top.file();
    if ((s.water.given || s.seabed.given) && !(s.gravity.norm() > 0))
        throw scenario_error(file, "gravity", top.line_of("gravity"),
                             "is required (non-zero) with [water] or [seabed]: it defines up");
    if ((s.water.given || s.seabed.given) && !(c.diameter_hydro > 0))
        throw scenario_error(file, "cable.diameter_hydro", 0,
                             "is required with [water] or [seabed] when the section has no d (m)");
    const std::pair<const char*, double> coefficients[] = {{"drag_normal", c.drag_normal},
                                                           {"drag_axial", c.drag_axial},
                                                           {"added_mass_normal", c.added_mass_normal},
                                                           {"added_mass_axial", c.added_mass_axial}};
    for (const auto& [key, value] : coefficients)
        if (value != 0 && !s.water.given)
            throw scenario_error(file, std::string("cable.") + key, 0, "needs a [water] table (the fluid it acts in)");
    if (c.initial_shape == "catenary") {
        if (!(s.gravity.norm() > 0))
            throw scenario_error(file, "gravity", top.line_of("gravity"),
                                 "is required (non-zero) with initial_shape = \"catenary\": it defines up");
        try {
            if (s.cable.dim == 3)  // the plane and the shape must exist, in the scenario's dimension
                (void)initial_catenary<3>(s);
            else
                (void)initial_catenary<2>(s);
        } catch (const std::invalid_argument& e) {
            throw scenario_error(file, "cable.to", 0, std::string("gives no catenary: ") + e.what());
        }
    }
    if (c.initial_shape == "rows") {
        try {  // the spline's slopes must be finite
            if (s.cable.dim == 3)
                (void)initial_spline<3>(s);
            else
                (void)initial_spline<2>(s);
        } catch (const std::invalid_argument& e) {
            throw scenario_error(file, "cable.initial_shape", 0, std::string("gives no spline: ") + e.what());
        }
    }
    if (!s.obstacles.empty() && !(c.diameter_hydro > 0))
        throw scenario_error(file, "cable.diameter_hydro", 0,
                             "is required with [[obstacle]] when the section has no d (m): the contact's diameter");
    if (s.water.given && s.seabed.given && !(s.seabed.height < s.water.surface))
        throw scenario_error(file, "seabed.height", s.seabed.line,
                             "must be below the water's surface (" + aancf::options::format_number(s.water.surface) +
                                 " m), got " + aancf::options::format_number(s.seabed.height));
}

}  // namespace aancf::scenarios::detail
