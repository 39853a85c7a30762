#pragma once
/// @file option_sections.hpp
/// An option table (aancf/options/option_table.hpp) read from a table of a scenario: its keys into the
/// fields, and its validation's messages in the scenario's spelling ("adaptivity.phi_min" and the key's line
/// instead of "--phi-min"). The [adaptivity] table is the mesh option table read this way; a host reads a
/// section of its own options with read_option_section.
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "aancf/options/mesh_options.hpp"
#include "aancf/options/option_table.hpp"
#include "aancf/scenario/scenario.hpp"
#include "aancf/scenario/toml_tables.hpp"

namespace aancf::scenarios {

namespace detail {

/// "--phi-min must be less than --phi-max (0.6), got 0.7" -> "must be less than adaptivity.phi_max (0.6), got
/// 0.7" with the key of the first option named; also returns that key. For the messages of the shared
/// program layer that combine options (its run-size check), whose options are the mesh option table's.
inline std::string translate_option_message(std::string message, std::string& first_key) {
    first_key.clear();
    for (const auto& k : aancf::options::mesh_options::table().entries()) {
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
inline aancf::options::option_spelling section_spelling(const std::string& section,
                                                        const std::vector<aancf::options::bound_option>& options) {
    return [section, &options](const std::string& option) {
        for (const auto& b : options)
            if (b.option == option) return section + "." + b.key;
        return "--" + option;
    };
}

/// Reads the keys of `options` that r has, each as its field's type (a string, a number, an integer).
inline void read_bound_options(table_reader& r, const std::vector<aancf::options::bound_option>& options) {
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
                         const std::vector<aancf::options::bound_option>& options, Check&& check) {
    try {
        check(section_spelling(section, options));
    } catch (const aancf::options::option_error& e) {
        for (const auto& b : options)
            if (b.option == e.option())
                throw scenario_error(r.file(), section + "." + b.key, r.line_of(b.key), e.rest());
        throw scenario_error(r.file(), "[" + section + "]", r.line(), e.what());
    }
}

}  // namespace detail

/// Reads the keys of an option table (`table.bind(object)`) from the table [section] of a scenario's text
/// into their fields, then calls check(spelling) (e.g. the table's validate), whose option_error becomes a
/// scenario_error naming "<section>.<key>" and its line; an unknown key of the section is refused as in
/// read_scenario. For a section of a host's own options.
inline void read_option_section(std::string_view text, const std::string& file, const std::string& section,
                                const std::vector<aancf::options::bound_option>& options,
                                const std::function<void(const aancf::options::option_spelling&)>& check) {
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

}  // namespace aancf::scenarios
