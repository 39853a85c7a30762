#pragma once
/// @file toml_tables.hpp
/// The scenario reader's access to a TOML table (toml++): typed getters whose errors name the key and its
/// line, the check that a table has no unknown key, and the values several sections share (time functions,
/// node references). Internal to read_scenario.hpp.
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "aancf/model/time_function.hpp"
#include "aancf/options/option_table.hpp"
#include "aancf/scenario/scenario.hpp"

namespace aancf::scenarios {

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
        if (!ok(v)) fail(key, condition, aancf::options::format_number(v));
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

    /// The rows [[a, b, ...], ...] at key, each of `columns` finite numbers; any other value fails with
    /// (key, allowed, the value). Empty if the array is.
    std::vector<std::array<double, 4>> rows(const std::string& key, std::size_t columns, const std::string& allowed) {
        const toml::node* v = get(key);
        const auto* a = v ? v->as_array() : nullptr;
        if (!a) fail(key, allowed, v ? describe(*v) : std::string("nothing"));
        std::vector<std::array<double, 4>> out;
        for (const auto& row : *a) {
            const auto* cells = row.as_array();
            if (!cells || cells->size() != columns) fail(key, allowed, describe(*v));
            std::array<double, 4> values{};
            for (std::size_t k = 0; k < columns; ++k) {
                const auto& cell = (*cells)[k];
                if (auto i = cell.as_integer())
                    values[k] = static_cast<double>(i->get());
                else if (auto f = cell.as_floating_point())
                    values[k] = f->get();
                else
                    fail(key, allowed, describe(*v));
                if (!std::isfinite(values[k])) fail(key, allowed, describe(*v));
            }
            out.push_back(values);
        }
        return out;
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

/// The TOML document of a scenario's text; a syntax error names the file and line.
inline toml::table parse_toml(std::string_view text, const std::string& file) {
    try {
        return toml::parse(text, file);
    } catch (const toml::parse_error& e) {
        throw scenario_error(file, "(syntax)", e.source().begin.line,
                             "is not valid TOML: " + std::string(e.description()));
    }
}
}  // namespace detail
}  // namespace aancf::scenarios
