// The scenario reader of aancf-run (scenario.hpp): toml++ tables into a checked `scenario`.
#include "scenario.hpp"

#include <toml++/toml.h>

namespace aancf_run {

namespace detail {

inline std::string describe(const toml::node& node) {
    std::ostringstream out;
    if (node.is_table()) return "a table";
    if (node.is_array()) {
        out << *node.as_array();
        return out.str();
    }
    node.visit([&](auto&& v) { out << v; });
    return out.str();
}

/// One table of the file: typed getters that name the key and its line in errors; finish() refuses unknown keys.
class table_reader {
public:
    table_reader(const toml::table& table, std::string name, std::string file)
        : table_(table), name_(std::move(name)), file_(std::move(file)) {}

    const std::string& file() const { return file_; }
    std::string key_name(const std::string& key) const { return name_.empty() ? key : name_ + "." + key; }
    std::size_t line() const { return table_.source().begin.line; }

    const toml::node* get(const std::string& key) const { return table_.get(key); }
    bool has(const std::string& key) const { return table_.contains(key); }
    std::size_t line_of(const std::string& key) const {
        const toml::node* n = table_.get(key);
        return n ? n->source().begin.line : line();
    }

    [[noreturn]] void fail(const std::string& key, const std::string& condition, const std::string& got) const {
        throw scenario_error(file_, key_name(key), line_of(key), "must be " + condition + ", got " + got);
    }
    [[noreturn]] void fail_message(const std::string& key, const std::string& message) const {
        throw scenario_error(file_, key_name(key), line_of(key), message);
    }

    std::optional<double> optional_number(const std::string& key) {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        if (auto i = n->as_integer()) return static_cast<double>(i->get());
        if (auto f = n->as_floating_point()) return f->get();
        fail(key, "a number", describe(*n));
    }
    double number(const std::string& key, double fallback) { return optional_number(key).value_or(fallback); }
    double required_number(const std::string& key, const std::string& meaning) {
        if (!has(key)) throw scenario_error(file_, key_name(key), line(), "is required (" + meaning + ")");
        return *optional_number(key);
    }
    /// A number that must satisfy ok(v); `condition` says what it must be.
    template <class Check>
    double checked_number(const std::string& key, double fallback, Check ok, const std::string& condition) {
        const double v = number(key, fallback);
        if (!ok(v)) fail(key, condition, aancf_program::format_number(v));
        return v;
    }

    int integer(const std::string& key, int fallback, std::int64_t low, std::int64_t high) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        const auto i = n->as_integer();
        const std::string range = "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
        if (!i) fail(key, range, describe(*n));
        if (i->get() < low || i->get() > high) fail(key, range, std::to_string(i->get()));
        return static_cast<int>(i->get());
    }

    bool boolean(const std::string& key, bool fallback) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (auto b = n->as_boolean()) return b->get();
        fail(key, "true or false", describe(*n));
    }

    std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
        const toml::node* n = get(key);
        std::string list;
        for (std::size_t k = 0; k < allowed.size(); ++k)
            list += (k ? (k + 1 == allowed.size() ? " or " : ", ") : "") + ("\"" + allowed[k] + "\"");
        if (!n) {
            if (fallback.empty()) throw scenario_error(file_, key_name(key), line(), "is required: " + list);
            return fallback;
        }
        const auto s = n->as_string();
        if (!s) fail(key, list, describe(*n));
        if (std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end())
            fail(key, list, "\"" + s->get() + "\"");
        return s->get();
    }

    std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        const auto a = n->as_array();
        if (!a) fail(key, "an array of numbers", describe(*n));
        std::vector<double> out;
        for (const auto& item : *a) {
            if (auto i = item.as_integer())
                out.push_back(static_cast<double>(i->get()));
            else if (auto f = item.as_floating_point())
                out.push_back(f->get());
            else
                fail(key, "an array of numbers", describe(*n));
        }
        return out;
    }

    /// A position, direction, force or acceleration of the cable's dimension: [x, y] (z = 0) or [x, y, z].
    Eigen::Vector3d vector(const std::string& key, const Eigen::Vector3d& fallback, int dim) {
        if (!has(key)) return fallback;
        const auto v = numbers(key, {});
        const bool finite = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
        if (v.size() != std::size_t(dim) || !finite) {
            if (dim == 3) fail(key, "3 finite numbers [x, y, z] (cable.dim = 3)", describe(*table_.get(key)));
            fail(key, "two finite numbers [x, y]",
                 describe(*table_.get(key)) + (v.size() == 3 ? " (set cable.dim = 3 for a cable in space)" : ""));
        }
        return {v[0], v[1], dim == 3 ? v[2] : 0.0};
    }

    const toml::table* subtable(const std::string& key) {
        const toml::node* n = get(key);
        if (!n) return nullptr;
        if (!n->is_table()) fail(key, "a table { type = \"...\", ... }", describe(*n));
        return n->as_table();
    }

    /// Refuses every key that is not one of `known`, naming the keys this table takes. Called before the
    /// values are read (a misspelt key is reported as such, not as the missing key it was meant to be).
    void finish(const std::vector<std::string>& known) const {
        for (auto&& [key, node] : table_) {
            const std::string k(key.str());
            if (std::find(known.begin(), known.end(), k) != known.end()) continue;
            std::string list;
            for (std::size_t i = 0; i < known.size(); ++i) list += (i ? ", " : "") + known[i];
            throw scenario_error(file_, key_name(k), key.source().begin.line,
                                 "is not a key of " +
                                     (name_.empty() ? std::string("the top level") : "[" + name_ + "]") +
                                     " (it takes " + list + ")");
        }
    }

private:
    const toml::table& table_;
    std::string name_, file_;
};

/// A time function table { type = "...", ... } (aancf::time_function's kinds and parameters).
inline aancf::time_function<double> read_time_function(const toml::table& table, const std::string& name,
                                                       const std::string& file) {
    table_reader r(table, name, file);
    const std::string type = r.choice("type", "constant", {"constant", "ramp", "step", "smooth_step", "sine", "table"});
    using tf = aancf::time_function<double>;
    const double inf = std::numeric_limits<double>::infinity();
    tf f;
    std::vector<std::string> known{"type"};
    if (type == "constant") known.insert(known.end(), {"value"});
    if (type == "ramp" || type == "smooth_step") known.insert(known.end(), {"start", "end", "from", "to"});
    if (type == "step") known.insert(known.end(), {"at", "from", "to"});
    if (type == "sine") known.insert(known.end(), {"amplitude", "period", "phase", "start", "until", "offset"});
    if (type == "table") known.insert(known.end(), {"times", "values"});
    r.finish(known);
    try {
        if (type == "constant") {
            f = tf::constant(r.number("value", 1));
        } else if (type == "ramp" || type == "smooth_step") {
            const double start = r.required_number("start", "s, where the transition starts");
            const double end = r.required_number("end", "s, where it ends");
            const double from = r.number("from", 0), to = r.number("to", 1);
            f = type == "ramp" ? tf::ramp(start, end, from, to) : tf::smooth_step(start, end, from, to);
        } else if (type == "step") {
            const double at = r.required_number("at", "s, the time of the jump");
            f = tf::step(at, r.number("from", 0), r.number("to", 1));
        } else if (type == "sine") {
            const double amplitude = r.required_number("amplitude", "the amplitude");
            const double period = r.required_number("period", "s");
            f = tf::sine(amplitude, period, r.number("phase", 0), r.number("start", 0), r.number("until", inf),
                         r.number("offset", 0));
        } else {
            if (!r.has("times")) r.fail_message("times", "is required (s, ascending)");
            if (!r.has("values")) r.fail_message("values", "is required (one per time)");
            const auto times = r.numbers("times", {}), values = r.numbers("values", {});
            f = tf::table(times, values);
        }
    } catch (const scenario_error&) {
        throw;
    } catch (const std::invalid_argument& e) {
        // the library's message whole: its owner names the kind ("time_function::ramp: end must be ...")
        throw scenario_error(file, name, table.source().begin.line,
                             "is not a valid time function: " + std::string(e.what()));
    }
    return f;
}

/// A time function key: absent (f = 1), or a table.
inline aancf::time_function<double> time_function_key(table_reader& r, const std::string& key) {
    const toml::table* t = r.subtable(key);
    if (!t) return {};
    return read_time_function(*t, r.key_name(key), r.file());
}

inline node_reference read_node(table_reader& r, const std::string& key, std::size_t nodes, bool required) {
    node_reference out;
    out.line = r.line_of(key);
    const toml::node* n = r.get(key);
    const std::string allowed =
        "\"start\", \"end\" or a node index in [0, " + std::to_string(nodes - 1) + "] of the initial mesh";
    if (!n) {
        if (required) throw scenario_error(r.file(), r.key_name(key), r.line(), "is required: " + allowed);
        return out;
    }
    if (auto s = n->as_string()) {
        if (s->get() != "start" && s->get() != "end") r.fail(key, allowed, describe(*n));
        out.where = s->get();
        return out;
    }
    if (auto i = n->as_integer()) {
        if (i->get() < 0 || i->get() >= static_cast<std::int64_t>(nodes)) r.fail(key, allowed, describe(*n));
        out.where = std::to_string(i->get());
        return out;
    }
    r.fail(key, allowed, describe(*n));
}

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
              "initial_velocity"});
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
    // the dimension first: it gives every vector of the file its length
    if (const toml::node* n = r.get("dim")) {
        const auto i = n->as_integer();
        if (!i || (i->get() != 2 && i->get() != 3)) r.fail("dim", "2 (planar) or 3 (spatial)", describe(*n));
        c.dim = static_cast<int>(i->get());
    }
    // the mesh: elements or nodes
    if (r.has("elements") && r.has("nodes"))
        r.fail_message("nodes", "and cable.elements exclude each other: give one (line " +
                                    std::to_string(r.line_of("elements")) + ")");
    if (r.has("nodes")) {
        c.nodes = r.numbers("nodes", {});
        if (c.nodes.size() < 2)
            r.fail("nodes", "at least two material coordinates [m]", std::to_string(c.nodes.size()));
        if (c.nodes.front() != 0)
            r.fail("nodes", "material coordinates that start at 0", aancf_program::format_number(c.nodes.front()));
        for (std::size_t k = 1; k < c.nodes.size(); ++k)
            if (!(std::isfinite(c.nodes[k]) && c.nodes[k] > c.nodes[k - 1]))
                r.fail("nodes", "increasing and finite",
                       aancf_program::format_number(c.nodes[k]) + " after " +
                           aancf_program::format_number(c.nodes[k - 1]));
        if (c.nodes.size() > 100001) r.fail("nodes", "at most 100001 coordinates", std::to_string(c.nodes.size()));
        c.length =
            r.has("length") ? r.checked_number("length", 0, positive, "positive and finite (m)") : c.nodes.back();
        if (c.length != c.nodes.back())
            r.fail("length", "the last of cable.nodes (" + aancf_program::format_number(c.nodes.back()) + ")",
                   aancf_program::format_number(c.length));
    } else {
        c.length = r.required_number("length", "m, the reference length");
        if (!positive(c.length)) r.fail("length", "positive and finite (m)", aancf_program::format_number(c.length));
        c.elements = r.integer("elements", 0, 1, 100000);
        if (!r.has("elements")) r.fail_message("elements", "is required (or cable.nodes): the initial uniform mesh");
        // the uniform mesh's node coordinates are length x j / elements (line_mesh)
        if (!std::isfinite(c.length * c.elements))
            r.fail("length",
                   "small enough that length x cable.elements (" + std::to_string(c.elements) + ") is finite (m)",
                   aancf_program::format_number(c.length));
    }
    c.start = r.vector("start", {0, 0, 0}, c.dim);
    c.direction = r.vector("direction", {1, 0, 0}, c.dim);
    if (!(c.direction.norm() > 0))
        r.fail("direction", "a vector of positive length", c.dim == 3 ? "[0, 0, 0]" : "[0, 0]");
    c.direction.normalize();
    c.stretch = r.checked_number(
        "stretch", 0, [](double v) { return std::isfinite(v) && v > -1 && v < 1; },
        "in (-1, 1) (|r_x| - 1 of the initial configuration)");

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
    const double pi = 3.14159265358979323846;
    double EA = 0, EI = 0, area = 0;
    try {
        if (resultants) {
            EA = r.required_number("EA", "N, the axial stiffness");
            EI = r.required_number("EI", "N m^2, the bending stiffness (0: a pure cable)");
            if (r.has("A")) area = r.number("A", 0);
        } else if (material) {
            const double E = r.number("E", 0);
            if (!positive(E)) r.fail("E", "positive and finite (Pa)", aancf_program::format_number(E));
            if (r.has("d")) {
                const double d = r.number("d", 0);
                if (!positive(d)) r.fail("d", "positive and finite (m)", aancf_program::format_number(d));
                // the library's circular section (A = pi d^2/4, I = pi d^4/64), so that a scenario reproduces
                // the programs to the last bit
                const auto p = aancf::cable_properties<double>::circular(E, 1.0, d);
                EA = p.EA;
                EI = p.EI;
                area = pi * d * d / 4;
            } else if (r.has("A")) {
                area = r.number("A", 0);
                if (!positive(area)) r.fail("A", "positive and finite (m^2)", aancf_program::format_number(area));
                const double I = r.required_number("I", "m^4, the second moment of area (0: a pure cable)");
                if (!non_negative(I)) r.fail("I", "non-negative and finite (m^4)", aancf_program::format_number(I));
                EA = E * area;
                EI = E * I;
            } else {
                r.fail_message("E", "needs cable.d (a circular section) or cable.A and cable.I");
            }
        } else {
            throw scenario_error(r.file(), "cable.EA", r.line(),
                                 "is required: the section as EA and EI, or E with d, or E with A and I");
        }
        if (!r.has("d") && !r.has("A") && r.has("rho"))
            r.fail_message("rho", "needs cable.d or cable.A for the mass per length; or give cable.rhoA");
        if (!r.has("rhoA") && !r.has("rho"))
            throw scenario_error(r.file(), "cable.rhoA", r.line(),
                                 "is required (kg/m; or cable.rho in kg/m^3 with d or A)");
        double rhoA = 0;
        if (r.has("rhoA")) {
            rhoA = r.number("rhoA", 0);
            if (!positive(rhoA)) r.fail("rhoA", "positive and finite (kg/m)", aancf_program::format_number(rhoA));
        } else {
            const double rho = r.number("rho", 0);
            if (!positive(rho)) r.fail("rho", "positive and finite (kg/m^3)", aancf_program::format_number(rho));
            if (r.has("d")) {
                const double d = r.number("d", 0);
                rhoA = aancf::cable_properties<double>::circular(1.0, rho, d).rhoA;
            } else {
                rhoA = rho * area;
            }
        }
        if (!positive(EA)) r.fail("EA", "positive and finite (N)", aancf_program::format_number(EA));
        if (!non_negative(EI))
            r.fail("EI", "non-negative and finite (N m^2; 0: a pure cable)", aancf_program::format_number(EI));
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
                "objective_damping_scale", aancf::cable_properties<double>::default_objective_damping_scale,
                non_negative, "non-negative and finite (1/m)"));
        }
    } catch (const std::invalid_argument& e) {
        if (dynamic_cast<const scenario_error*>(&e)) throw;
        throw scenario_error(r.file(), "[cable]", r.line(), std::string("section: ") + e.what());
    }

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
    // initial velocity: [v_x, v_y] or a table of rows [s, v_x, v_y] (in space [v_x, v_y, v_z], [s, v_x, v_y, v_z])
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
            const std::size_t columns = std::size_t(c.dim) + 1;
            for (const auto& row : *a) {
                const auto* cells = row.as_array();
                if (!cells || cells->size() != columns) r.fail("initial_velocity", allowed, describe(*v));
                std::array<double, 4> values{};
                for (std::size_t k = 0; k < columns; ++k) {
                    const auto& cell = (*cells)[k];
                    if (auto i = cell.as_integer())
                        values[k] = static_cast<double>(i->get());
                    else if (auto f = cell.as_floating_point())
                        values[k] = f->get();
                    else
                        r.fail("initial_velocity", allowed, describe(*v));
                    if (!std::isfinite(values[k])) r.fail("initial_velocity", allowed, describe(*v));
                }
                if (values[0] < 0 || values[0] > c.length ||
                    (!c.velocity_table.empty() && !(values[0] > c.velocity_table.back()[0])))
                    r.fail("initial_velocity", allowed, describe(*v));
                c.velocity_table.push_back(values);
            }
            if (c.velocity_table.empty()) r.fail("initial_velocity", allowed, "[]");
        }
    }
}

/// A node's coordinate: x, y, slope_x, slope_y; in space (cable.dim = 3) also z, slope_z.
inline aancf::node_coordinate read_coordinate(table_reader& r, int dim) {
    const std::vector<std::string> planar{"x", "y", "slope_x", "slope_y"},
        spatial{"x", "y", "z", "slope_x", "slope_y", "slope_z"};
    return aancf::node_coordinate_from_string(r.choice("coordinate", "", dim == 3 ? spatial : planar), dim);
}

inline support_spec read_support(table_reader& r, const scenario& s) {
    support_spec out;
    out.line = r.line();
    out.type = r.choice("type", "", {"pinned", "clamped", "fixed", "prescribed", "slider"});
    std::vector<std::string> known{"at", "type"};
    if (out.type == "prescribed") known.insert(known.end(), {"coordinate", "value"});
    if (out.type == "slider") known.push_back("coordinate");
    r.finish(known);
    out.at = read_node(r, "at", s.cable.node_count(), true);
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
            r.fail("mass", "positive and finite (kg)", aancf_program::format_number(out.mass));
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

inline void read_analysis(table_reader& r, scenario& s) {
    auto& a = s.analysis;
    a.type = r.choice("type", "", {"static", "dynamic", "modes"});
    std::vector<std::string> known{"type"};
    if (a.type == "dynamic") {
        known.insert(known.end(), {"t_end", "dt", "alpha", "output_every", "newton", "start_from_static"});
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
        if (!positive(a.t_end)) r.fail("t_end", "positive and finite (s)", aancf_program::format_number(a.t_end));
        a.dt = r.required_number("dt", "s, the time step");
        if (!positive(a.dt)) r.fail("dt", "positive and finite (s)", aancf_program::format_number(a.dt));
        a.alpha = r.checked_number(
            "alpha", -0.1, [](double v) { return std::isfinite(v) && v >= -1.0 / 3 && v <= 0; }, "in [-1/3, 0]");
        a.output_every = r.checked_number("output_every", 0.01, positive, "positive and finite (s)");
        a.newton = r.choice("newton", "modified", {"modified", "full"});
    }
    if (a.type == "modes") a.count = r.integer("count", 3, 1, 100000);
    try {
        a.statics.validate();
    } catch (const std::invalid_argument& e) {
        throw scenario_error(r.file(), "[analysis]", r.line(), e.what());
    }
}

/// "--phi-min must be less than --phi-max (0.6), got 0.7" -> "must be less than adaptivity.phi_max (0.6), got
/// 0.7" with the key of the first option named; also returns that key. For the messages of the shared
/// program layer that combine options (its run-size check), whose options are the mesh option table's.
std::string translate_option_message(std::string message, std::string& first_key) {
    first_key.clear();
    for (const auto& k : aancf_program::mesh_options::table().entries()) {
        if (!k.in_scenario) continue;
        const std::string option = "--" + k.option;
        for (std::size_t at = message.find(option); at != std::string::npos; at = message.find(option, at)) {
            const std::size_t after = at + option.size();
            if (after < message.size() &&
                (std::isalnum(static_cast<unsigned char>(message[after])) || message[after] == '-')) {
                at = after;
                continue;
            }
            if (first_key.empty() || at == 0) first_key = k.key;
            message.replace(at, option.size(), "adaptivity." + k.key);
        }
    }
    return message;
}

/// The scenario's spelling of an option of `options`: "<section>.<key>" ("--<option>" if the section has no key).
inline aancf_program::option_spelling section_spelling(const std::string& section,
                                                       const std::vector<aancf_program::bound_option>& options) {
    return [section, &options](const std::string& option) {
        for (const auto& b : options)
            if (b.option == option) return section + "." + b.key;
        return "--" + option;
    };
}

/// Reads the keys of `options` that r has, each as its field's type (a string, a number, an integer).
inline void read_bound_options(table_reader& r, const std::vector<aancf_program::bound_option>& options) {
    for (const auto& b : options) {
        const std::string& key = b.key;
        if (auto* text = std::get_if<std::string*>(&b.field)) {
            const toml::node* n = r.get(key);
            if (!n) continue;
            if (!n->is_string()) r.fail(key, "a string", describe(*n));
            **text = n->as_string()->get();
        } else if (auto* number = std::get_if<double*>(&b.field)) {
            **number = r.number(key, **number);
        } else if (auto* whole = std::get_if<int*>(&b.field)) {
            **whole = r.integer(key, **whole, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
        }
    }
}

/// Runs check(spelling) with the section's spelling of `options`; an option_error becomes a scenario_error
/// naming the key and its line ("[section]" and the table's line for an option the section has no key of).
template <class Check>
void check_bound_options(const table_reader& r, const std::string& section,
                         const std::vector<aancf_program::bound_option>& options, Check&& check) {
    try {
        check(section_spelling(section, options));
    } catch (const aancf_program::option_error& e) {
        for (const auto& b : options)
            if (b.option == e.option())
                throw scenario_error(r.file(), section + "." + b.key, r.line_of(b.key), e.rest());
        throw scenario_error(r.file(), "[" + section + "]", r.line(), e.what());
    }
}

inline void read_adaptivity(table_reader& r, scenario& s) {
    auto& m = s.mesh;
    const auto options = aancf_program::mesh_options::table().bind(m);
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
    // the preset fills the options the scenario does not give; the mesh is always given (adaptive)
    aancf_program::apply_preset(m, dt, [&](const char* option) {
        const std::string name(option + 2);
        for (const auto& b : options)
            if (name == b.option) return r.has(b.key);
        return name == "mesh";
    });
    check_bound_options(r, "adaptivity", options,
                        [&](const aancf_program::option_spelling& spell) { m.validate(spell); });
}

inline void read_output(table_reader& r, scenario& s) {
    r.finish({"vtk_every", "snapshots", "probes", "samples"});
    auto& o = s.output;
    o.vtk_every = r.checked_number(
        "vtk_every", 0, [](double v) { return std::isfinite(v) && v >= 0; }, "non-negative and finite (s; 0: no VTK)");
    o.snapshots = r.numbers("snapshots", {});
    for (double t : o.snapshots)
        if (!(std::isfinite(t) && t >= 0 && (s.analysis.type != "dynamic" || t <= s.analysis.t_end)))
            r.fail("snapshots", "times in [0, analysis.t_end] (s)", aancf_program::format_number(t));
    o.probes = r.numbers("probes", {});
    if (o.probes.size() > aancf_program::max_probes)
        r.fail("probes", "at most " + std::to_string(aancf_program::max_probes) + " material coordinates",
               std::to_string(o.probes.size()));
    for (double p : o.probes)
        if (!(std::isfinite(p) && p >= 0 && p <= s.cable.length))
            r.fail("probes", "material coordinates in [0, cable.length] (m)", aancf_program::format_number(p));
    o.samples = r.integer("samples", 16, 2, aancf_program::max_curvature_samples);
}

/// The TOML document of a scenario's text; a syntax error names the file and line.
toml::table parse_toml(std::string_view text, const std::string& file) {
    try {
        return toml::parse(text, file);
    } catch (const toml::parse_error& e) {
        throw scenario_error(file, "(syntax)", e.source().begin.line,
                             "is not valid TOML: " + std::string(e.description()));
    }
}
}  // namespace detail

void read_option_section(std::string_view text, const std::string& file, const std::string& section,
                         const std::vector<aancf_program::bound_option>& options,
                         const std::function<void(const aancf_program::option_spelling&)>& check) {
    toml::table root = detail::parse_toml(text, file);
    const toml::table empty;
    const toml::node* n = root.get(section);
    if (n && !n->is_table())
        throw scenario_error(file, section, n->source().begin.line, "must be a table [" + section + "]");
    detail::table_reader r(n ? *n->as_table() : empty, section, file);
    std::vector<std::string> known;
    for (const auto& b : options) known.push_back(b.key);
    r.finish(known);
    detail::read_bound_options(r, options);
    detail::check_bound_options(r, section, options, check);
}

/// Reads and checks a scenario from its text; `file` names it in messages. Throws scenario_error.
scenario read_scenario(std::string_view text, const std::string& file) {
    toml::table root = detail::parse_toml(text, file);
    scenario s;
    s.file = file;
    detail::table_reader top(root, "", file);
    top.finish({"cable", "gravity", "support", "load", "analysis", "adaptivity", "output"});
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

}  // namespace aancf_run
