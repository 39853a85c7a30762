#pragma once
/// @file option_table.hpp
/// Each program option declared once, in a table (after deal.II's ParameterHandler::add_parameter and
/// MFEM's OptionsParser::AddOption): its command-line name, its run.json and scenario key, the field it sets
/// (a member pointer), its unit, its range or choices, its help; its default is the field's initialiser.
/// From the table come the command-line registration (add_to, for a CLI11 app), the validation (validate, whose messages name the
/// option as the user spelt it: "--phi-min" on the command line, "adaptivity.phi_min" in a scenario), the
/// run.json "parameters" (to_json), the scenario reader's keys (bind: scenario.hpp reads them), and the check
/// that docs/PARAMETERS.md lists every option with its unit and range (undocumented).
///
///     struct knobs { double gain = 2; };
///     aancf::options::option_table<knobs> table;
///     table.add("gain", "gain", &knobs::gain, "-", "the gain").positive();
///     table.add_to(app, k);            // --gain
///     table.validate(k);               // throws option_error "--gain must be positive and finite, got 0"
///     table.to_json(k, parameters);    // "gain": 2
/// The table itself depends on neither library: add_to takes any CLI11-like app and to_json any
/// nlohmann-like JSON object, so that the scenario reader (aancf/scenario) uses it without them.
#include <cmath>
#include <cstddef>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace aancf::options {

/// Throws std::invalid_argument "--<option> must be <condition>, got <value>".
[[noreturn]] inline void reject_option(const std::string& option, const std::string& condition,
                                       const std::string& value) {
    throw std::invalid_argument("--" + option + " must be " + condition + ", got " + value);
}

/// A number as the messages print it: the fewest significant digits (up to 17) that read back as v.
inline std::string format_number(double v) {
    std::string text;
    for (int digits = 6; digits <= 17; ++digits) {
        std::ostringstream s;
        s << std::setprecision(digits) << v;
        text = s.str();
        std::istringstream back(text);
        double read = 0;
        if ((back >> read) && read == v) break;
    }
    return text;
}

/// Throws unless v is positive and finite.
inline void require_positive_option(const char* option, double v) {
    if (!(std::isfinite(v) && v > 0)) reject_option(option, "positive and finite", format_number(v));
}

/// How the user spelt an option (its command-line name without "--" given), for messages: "--phi-min" on
/// the command line, "adaptivity.phi_min" in a scenario.
using option_spelling = std::function<std::string(const std::string& option)>;
inline std::string command_line_spelling(const std::string& option) { return "--" + option; }

/// A refused value: "<name> must be <condition>, got <value>", the name (and any option the condition
/// names) as the user spelt them.
class option_error : public std::invalid_argument {
public:
    option_error(std::string option, const std::string& name, std::string rest)
        : std::invalid_argument(name + " " + rest), option_(std::move(option)), rest_(std::move(rest)) {}
    /// The option's command-line name, without "--".
    const std::string& option() const { return option_; }
    /// What follows the name: "must be ..., got ...".
    const std::string& rest() const { return rest_; }

private:
    std::string option_, rest_;
};

/// `text` with every "{name}" replaced by spell(name): "less than {phi-max}" -> "less than --phi-max".
inline std::string spelled(const std::string& text, const option_spelling& spell) {
    std::string out;
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t open = text.find('{', at), close = open == std::string::npos ? open : text.find('}', open);
        if (close == std::string::npos) {
            out += text.substr(at);
            break;
        }
        out += text.substr(at, open - at) + spell(text.substr(open + 1, close - open - 1));
        at = close + 1;
    }
    return out;
}

/// Throws option_error "<spelt option> must be <condition>, got <value>".
[[noreturn]] inline void refuse_option(const std::string& option, const std::string& condition,
                                       const std::string& value, const option_spelling& spell) {
    throw option_error(option, spell(option), "must be " + spelled(condition, spell) + ", got " + value);
}

/// One option's field in one object, without the object's type: what a reader (the scenario's) sets.
struct bound_option {
    std::string option;  ///< command-line name, without "--"
    std::string key;     ///< scenario key
    std::variant<double*, int*, std::string*, bool*, std::vector<double>*> field;
};

/// The field of an option in an object of type Owner: a member, or a member of a member.
template <class Owner, class T>
using option_field = std::function<T&(Owner&)>;

/// One option of an option_table (its setters return it, to chain: add(...).positive()).
template <class Owner>
struct option_entry {
    using field_type =
        std::variant<option_field<Owner, double>, option_field<Owner, int>, option_field<Owner, std::string>,
                     option_field<Owner, bool>, option_field<Owner, std::vector<double>>>;

    std::string option;         ///< command-line name, without "--" ("phi-max")
    std::string key;            ///< run.json key ("" : none), and the scenario key if in_scenario ("phi_max")
    std::string scenario_name;  ///< aancf-run's scenario key of the value, when another section's
    field_type field;
    std::string unit;                  ///< as docs/PARAMETERS.md's unit column: "m", "rad", "-" (none)
    std::string help;                  ///< the --help text
    std::vector<std::string> aliases;  ///< more command-line names (without "--")
    bool in_scenario = true;           ///< the scenario's section has the key
    bool show_default = true;          ///< --help shows the default
    bool infinite_as_text = false;     ///< run.json: "inf" for an infinite value (JSON has no infinity)
    // the range: [low, high] (each end open or closed), finite or not; or a list of choices
    double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
    bool low_open = false, high_open = false, finite = true;
    std::vector<std::string> choices;
    bool empty_allowed = false;  ///< choices: "" (not given) is allowed too
    std::string condition;       ///< what a message says the value must be ({name}: another option)
    std::string doc_range;       ///< docs/PARAMETERS.md's range column, if not the one range_text() derives
    /// A check against other options, run after the range check (throws through refuse_option).
    std::function<void(const Owner&, const option_spelling&)> also;
    /// run.json has the key only where this is true (null: always).
    std::function<bool(const Owner&)> in_json;
    /// Checked right after this option (its command-line name), not in table order ("": in table order).
    std::string after;

    /// [low, high] with open or closed ends; finite: nan and inf are refused (else only nan).
    option_entry& range(double lo, double hi, bool lo_open, bool hi_open, bool must_be_finite, std::string what) {
        low = lo, high = hi, low_open = lo_open, high_open = hi_open, finite = must_be_finite;
        condition = std::move(what);
        return *this;
    }
    option_entry& positive() { return range(0, high, true, false, true, "positive and finite"); }
    option_entry& non_negative(const std::string& note = "") {
        return range(0, high, false, false, true, "non-negative and finite" + note);
    }
    option_entry& at_least(double lo, std::string what) { return range(lo, high, false, false, true, std::move(what)); }
    /// One of `allowed` (the message lists them: "a, b or c").
    option_entry& one_of(std::vector<std::string> allowed, bool or_empty = false) {
        choices = std::move(allowed);
        empty_allowed = or_empty;
        condition.clear();
        for (std::size_t k = 0; k < choices.size(); ++k)
            condition += (k ? (k + 1 == choices.size() ? " or " : ", ") : "") + choices[k];
        return *this;
    }
    /// What the messages say the value must be, instead of the condition the range setter wrote.
    option_entry& says(std::string what) {
        condition = std::move(what);
        return *this;
    }
    option_entry& alias(std::string name) {
        aliases.push_back(std::move(name));
        return *this;
    }
    option_entry& no_default_shown() {
        show_default = false;
        return *this;
    }
    option_entry& infinity_as_text() {
        infinite_as_text = true;
        return *this;
    }
    option_entry& not_in_scenario() {
        in_scenario = false;
        return *this;
    }
    option_entry& documented_range(std::string text) {
        doc_range = std::move(text);
        return *this;
    }
    option_entry& then(std::function<void(const Owner&, const option_spelling&)> check) {
        also = std::move(check);
        return *this;
    }
    option_entry& json_only_if(std::function<bool(const Owner&)> when) {
        in_json = std::move(when);
        return *this;
    }
    /// Checked right after `option` instead of in table order (so that a table in --help's order keeps an
    /// older order of the checks: which of two bad options a message names).
    option_entry& checked_after(std::string option) {
        after = std::move(option);
        return *this;
    }
    /// aancf-run's scenario key of the value ("analysis.dt"), for its messages.
    option_entry& in_scenario_as(std::string name) {
        scenario_name = std::move(name);
        return *this;
    }

    /// The field in o.
    template <class Visitor>
    decltype(auto) visit(Owner& o, Visitor&& f) const {
        return std::visit([&](const auto& get) -> decltype(auto) { return f(get(o)); }, field);
    }
    template <class Visitor>
    decltype(auto) visit(const Owner& o, Visitor&& f) const {
        return std::visit(
            [&](const auto& get) -> decltype(auto) {
                const auto& value = get(const_cast<Owner&>(o));  // read only
                return f(value);
            },
            field);
    }

    /// The range as docs/PARAMETERS.md's range column begins: "positive", ">= 1", "(0, 1]", "integer in
    /// [0, 100]", "`a`, `b`".
    std::string range_text() const {
        if (!doc_range.empty()) return doc_range;
        if (!choices.empty()) {
            std::string out;
            for (std::size_t k = 0; k < choices.size(); ++k) out += (k ? ", `" : "`") + choices[k] + "`";
            return out;
        }
        const bool whole = std::holds_alternative<option_field<Owner, int>>(field);
        const auto number = [&](double v) {
            return whole ? std::to_string(static_cast<long long>(v)) : format_number(v);
        };
        const bool bounded = whole ? high < std::numeric_limits<int>::max() : std::isfinite(high);
        std::string text;
        if (!bounded && low == 0 && low_open)
            text = "positive";
        else if (!bounded)
            text = ">= " + number(low);
        else
            text = std::string(whole ? "in " : "") + (low_open ? "(" : "[") + number(low) + ", " + number(high) +
                   (high_open ? ")" : "]");
        return whole ? "integer " + text : text;
    }

    /// Throws option_error unless the value in `o` is in range (then runs `also`).
    void check(const Owner& o, const option_spelling& spell) const {
        visit(o, [&](const auto& v) {
            using value_type = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<value_type, std::string>) {
                if (choices.empty() || (empty_allowed && v.empty())) return;
                for (const auto& c : choices)
                    if (v == c) return;
                refuse_option(option, condition, v, spell);
            } else if constexpr (std::is_same_v<value_type, int>) {
                if (!choices.empty()) {
                    for (const auto& c : choices)
                        if (std::to_string(v) == c) return;
                    refuse_option(option, condition, std::to_string(v), spell);
                }
                if (!condition.empty() && !in_range(v)) refuse_option(option, condition, std::to_string(v), spell);
            } else if constexpr (std::is_same_v<value_type, double>) {
                if (!condition.empty() && !in_range(v)) refuse_option(option, condition, format_number(v), spell);
            } else if constexpr (std::is_same_v<value_type, std::vector<double>>) {
                for (double x : v)
                    if (!condition.empty() && !in_range(x)) refuse_option(option, condition, format_number(x), spell);
            }
        });
        if (also) also(o, spell);
    }

    /// True if x is in [low, high] (ends open or closed), and finite if it must be.
    bool in_range(double x) const {
        return (!finite || std::isfinite(x)) && (low_open ? x > low : x >= low) && (high_open ? x < high : x <= high);
    }
};

/// The options of one struct Owner, in the order of --help, of the validation and of a scenario's keys.
template <class Owner>
class option_table {
public:
    using entry = option_entry<Owner>;

    /// Declares an option: --<option> on the command line, <key> in run.json and the scenario.
    template <class Field>
    entry& add(std::string option, std::string key, Field Owner::*field, std::string unit, std::string help) {
        return add_entry(std::move(option), std::move(key),
                         option_field<Owner, Field>([field](Owner& o) -> Field& { return o.*field; }), std::move(unit),
                         std::move(help));
    }
    /// Declares an option whose field is a member of the member `group` (program_parameters::cable, ...).
    template <class Group, class Field>
    entry& add(std::string option, std::string key, Group Owner::*group, Field Group::*field, std::string unit,
               std::string help) {
        return add_entry(std::move(option), std::move(key),
                         option_field<Owner, Field>([group, field](Owner& o) -> Field& { return (o.*group).*field; }),
                         std::move(unit), std::move(help));
    }

    const std::vector<entry>& entries() const { return entries_; }

    /// The entry of command-line name `option` (without "--"), or null.
    const entry* find(const std::string& option) const {
        for (const auto& e : entries_)
            if (e.option == option) return &e;
        return nullptr;
    }

    /// Registers every option with a CLI11 app (CLI::App), bound to the fields of o.
    template <class App>
    void add_to(App& app, Owner& o) const {
        for (const auto& e : entries_) {
            std::string names = "--" + e.option;
            for (const auto& a : e.aliases) names += ",--" + a;
            e.visit(o, [&](auto& field) {
                using value_type = std::decay_t<decltype(field)>;
                if constexpr (std::is_same_v<value_type, bool>) {
                    app.add_flag(names, field, e.help);
                } else {
                    auto* added = app.add_option(names, field, e.help);
                    if constexpr (std::is_same_v<value_type, std::vector<double>>) added->delimiter(',');
                    if (e.show_default) added->capture_default_str();
                }
            });
        }
    }

    /// Throws option_error for the first option out of its range, in table order, named by `spell`.
    void validate(const Owner& o, const option_spelling& spell = command_line_spelling) const {
        for (const auto& e : entries_)
            if (e.after.empty()) check_with_followers(e, o, spell);
    }

    /// Adds every option's run.json key and value to `parameters` (an nlohmann::json object).
    template <class Json>
    void to_json(const Owner& o, Json& parameters) const {
        for (const auto& e : entries_) {
            if (e.key.empty() || (e.in_json && !e.in_json(o))) continue;
            e.visit(o, [&](const auto& v) {
                if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>)
                    if (e.infinite_as_text && !std::isfinite(v)) {
                        parameters[e.key] = "inf";
                        return;
                    }
                parameters[e.key] = v;
            });
        }
    }

    /// The options of the scenario's section bound to o's fields, for a reader.
    std::vector<bound_option> bind(Owner& o) const {
        std::vector<bound_option> out;
        for (const auto& e : entries_)
            if (e.in_scenario) e.visit(o, [&](auto& field) { out.push_back({e.option, e.key, &field}); });
        return out;
    }

    /// The options that `doc` (docs/PARAMETERS.md's text) does not list with this table's unit and range: a
    /// table row whose first column names `--<option>` and whose unit column is the unit, its range column
    /// beginning with range_text(). One line per missing option, empty if all are there.
    std::vector<std::string> undocumented(const std::string& doc) const {
        std::vector<std::string> missing;
        for (const auto& e : entries_) {
            bool found = false;
            std::istringstream lines(doc);
            for (std::string line; !found && std::getline(lines, line);) {
                const auto cells = columns(line);
                if (cells.size() < 3 || cells[0].find("`--" + e.option + "`") == std::string::npos) continue;
                found = cells[1] == e.unit && cells[2].rfind(e.range_text(), 0) == 0;
            }
            if (!found)
                missing.push_back("--" + e.option + " | " + e.unit + " | " + e.range_text() + "... | " + e.help);
        }
        return missing;
    }

private:
    /// Checks e, then the entries checked_after it (and theirs).
    void check_with_followers(const entry& e, const Owner& o, const option_spelling& spell) const {
        e.check(o, spell);
        for (const auto& f : entries_)
            if (f.after == e.option) check_with_followers(f, o, spell);
    }

    /// The cells of a Markdown table row "| a | b | c |", trimmed.
    static std::vector<std::string> columns(const std::string& line) {
        std::vector<std::string> cells;
        if (line.empty() || line[0] != '|') return cells;
        std::size_t at = 1;
        for (std::size_t bar = line.find('|', at); bar != std::string::npos; bar = line.find('|', at)) {
            if (bar > 0 && line[bar - 1] == '\\') {  // an escaped \| inside a cell
                bar = line.find('|', bar + 1);
                if (bar == std::string::npos) break;
            }
            std::string cell = line.substr(at, bar - at);
            const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
            cells.push_back(first == std::string::npos ? std::string() : cell.substr(first, last - first + 1));
            at = bar + 1;
        }
        return cells;
    }

    entry& add_entry(std::string option, std::string key, typename entry::field_type field, std::string unit,
                     std::string help) {
        entry e;
        e.option = std::move(option);
        e.key = std::move(key);
        e.field = std::move(field);
        e.unit = std::move(unit);
        e.help = std::move(help);
        entries_.push_back(std::move(e));
        return entries_.back();
    }

    std::vector<entry> entries_;
};

}  // namespace aancf::options
