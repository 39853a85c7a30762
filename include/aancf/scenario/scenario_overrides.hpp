#pragma once
/// @file scenario_overrides.hpp
/// A scenario with some of its values replaced, as parameter studies need them ("cable.elements" = 48,
/// "analysis.dt" = 1e-3): each override is a dotted key and a TOML value, set in the parsed file before the reader
/// checks it, so that an overridden value is checked, and named in errors, as if it had been in the file. The
/// canonical text (scenario_text) is the file after its overrides in one deterministic form: what a study hashes
/// to know a case again.
///
///     std::vector<aancf::scenarios::scenario_override> o = {{"cable.elements", "48"}, {"analysis.dt", "1e-3"}};
///     toml::table t = aancf::scenarios::parse_with_overrides(text, "falling_cable.toml", o);
///     aancf::scenarios::scenario s = aancf::scenarios::read_scenario_table(t, "falling_cable.toml");
///
/// Keys: table names and keys separated by dots; `name[k]` is the k-th (from 0) table of an array of tables
/// ([[support]], [[load]], [[obstacle]]), or the k-th value of an array. A missing key or table is created (the
/// reader then refuses a key it does not know, as in a file); a path through a value that is not a table is a
/// scenario_error naming the override.
#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "aancf/scenario/scenario.hpp"
#include "aancf/scenario/toml_tables.hpp"

namespace aancf::scenarios {

/// One replaced value: key = "cable.elements" or "support[0].at", value = TOML text ("48", "\"end\"", "[0.0, -9.81]").
struct scenario_override {
    std::string key;
    std::string value;
};

namespace detail {

/// "support[0]" -> ("support", 0); "cable" -> ("cable", -1). Throws scenario_error naming the override.
inline std::pair<std::string, long> split_override_component(const std::string& part, const std::string& file,
                                                             const std::string& key) {
    const std::size_t open = part.find('[');
    if (open == std::string::npos) {
        if (part.empty()) throw scenario_error(file, key, 0, "(an override) has an empty component");
        return {part, -1};
    }
    const std::string name = part.substr(0, open), index = part.substr(open + 1);
    if (name.empty() || index.size() < 2 || index.back() != ']' ||
        !std::all_of(index.begin(), index.end() - 1,
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        throw scenario_error(file, key, 0, "(an override) must be dotted names, each optionally name[k], got " + key);
    return {name, std::stol(index.substr(0, index.size() - 1))};
}

/// The value of an override: its TOML text parsed on its own (throws scenario_error naming the key).
inline toml::node_view<toml::node> parse_override_value(toml::table& holder, const scenario_override& o,
                                                        const std::string& file) {
    try {
        holder = toml::parse("value = " + o.value, file);
    } catch (const toml::parse_error& e) {
        throw scenario_error(
            file, o.key, 0,
            "(an override) is not a TOML value: " + o.value + " (" + std::string(e.description()) + ")");
    }
    return holder["value"];
}

/// Sets override o in root (creating the tables on its path).
inline void apply_override(toml::table& root, const scenario_override& o, const std::string& file) {
    std::vector<std::string> parts;
    std::stringstream path(o.key);
    for (std::string part; std::getline(path, part, '.');) parts.push_back(part);
    if (parts.empty() || o.key.back() == '.')
        throw scenario_error(file, o.key, 0, "(an override) has an empty component");
    toml::table holder;
    const auto value = parse_override_value(holder, o, file);
    toml::node* at = &root;  // the table or array the next component names a member of
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const auto [name, index] = split_override_component(parts[k], file, o.key);
        const bool last = k + 1 == parts.size();
        auto* table = at->as_table();
        if (!table) throw scenario_error(file, o.key, 0, "(an override): " + name + " is not inside a table");
        if (index < 0) {
            if (last) {
                table->insert_or_assign(name, *value.node());
                return;
            }
            if (!table->contains(name)) table->insert(name, toml::table{});
            at = table->get(name);
            continue;
        }
        auto* array = table->get(name) ? table->get(name)->as_array() : nullptr;
        if (!array || static_cast<std::size_t>(index) >= array->size())
            throw scenario_error(file, o.key, 0,
                                 "(an override): " + name + " has no element " + std::to_string(index) + " (from 0)");
        if (last) {
            array->replace(array->begin() + index, *value.node());
            return;
        }
        at = array->get(static_cast<std::size_t>(index));
    }
}

}  // namespace detail

/// The scenario text parsed, with the overrides set in order. Throws scenario_error (syntax, a bad override).
inline toml::table parse_with_overrides(std::string_view text, const std::string& file,
                                        const std::vector<scenario_override>& overrides) {
    toml::table root = detail::parse_toml(text, file);
    for (const auto& o : overrides) detail::apply_override(root, o, file);
    return root;
}

/// The canonical text of a parsed scenario: toml++'s formatting of it (keys sorted within each table, numbers
/// in their shortest exact form), the same for the same values however the file wrote them.
inline std::string scenario_text(const toml::table& root) {
    std::ostringstream out;
    out << toml::toml_formatter(root, toml::format_flags::none);
    return out.str();
}

}  // namespace aancf::scenarios
