#pragma once
/// @file scenario_runner.hpp
/// A small helper of the scenario tests: runs aancf-run on a shipped scenario (examples/scenarios), optionally
/// with some of its lines replaced (a finer mesh, a shorter run), and reads what it wrote.
///
///     auto run = scenario_runner::run("cantilever_tip_force", {{"elements", "elements = 32"}}, "_32");
///     REQUIRE(run.exit_status == 0);
///     double tip_y = run.result["tip"][1];
///     auto configuration = scenario_runner::read_csv(run.folder + "/configuration.csv");
///
/// The paths come from the build (compile definitions AANCF_RUN_PROGRAM, AANCF_SCENARIOS, AANCF_TEST_OUT).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

namespace scenario_runner {

/// A CSV file: its header and its numeric columns (a column that is not numeric reads as NaN).
struct csv_table {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;

    std::size_t column(const std::string& name) const {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        throw std::runtime_error("no column " + name);
    }
    std::vector<double> values(const std::string& name) const {
        const std::size_t k = column(name);
        std::vector<double> out;
        for (const auto& row : rows) out.push_back(row.at(k));
        return out;
    }
};

inline std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    std::string cell;
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    return cells;
}

inline csv_table read_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    csv_table table;
    std::string line;
    std::getline(in, line);
    table.header = split(line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        for (const auto& cell : split(line)) {
            char* end = nullptr;
            const double v = std::strtod(cell.c_str(), &end);
            row.push_back(end != cell.c_str() && *end == '\0' ? v : std::nan(""));
        }
        table.rows.push_back(std::move(row));
    }
    return table;
}

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// Runs a command through the shell; returns its exit status and its stdout and stderr together.
inline std::pair<int, std::string> shell(const std::string& command, const std::string& capture) {
    const int status = std::system((command + " > '" + capture + "' 2>&1").c_str());
    const int exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return {exit_status, read_text(capture)};
}

struct run_output {
    int exit_status = -1;
    std::string messages;   ///< stdout and stderr
    std::string folder;     ///< --out
    nlohmann::json result;  ///< result.json (null if none)
};

inline std::string out_root() { return AANCF_TEST_OUT; }

/// The text of examples/scenarios/<name>.toml with each line that starts with a key of `replace` (followed
/// by " =") replaced by its value, and `append` added at the end.
inline std::string scenario_text(const std::string& name, const std::map<std::string, std::string>& replace,
                                 const std::string& append = "") {
    std::ifstream in(std::string(AANCF_SCENARIOS) + "/" + name + ".toml");
    if (!in) throw std::runtime_error("no scenario " + name);
    std::string text, line;
    while (std::getline(in, line)) {
        for (const auto& [key, value] : replace)
            if (line.rfind(key + " =", 0) == 0) line = value;
        text += line + "\n";
    }
    return text + append;
}

/// Runs aancf-run on a scenario text written to <out>/<tag>.toml, into <out>/<tag>/.
inline run_output run_text(const std::string& text, const std::string& tag, const std::string& options = "--quiet") {
    namespace fs = std::filesystem;
    fs::create_directories(out_root());
    const std::string file = out_root() + "/" + tag + ".toml";
    std::ofstream(file) << text;
    run_output out;
    out.folder = out_root() + "/" + tag;
    fs::remove_all(out.folder);
    const auto [status, messages] =
        shell(std::string("'") + AANCF_RUN_PROGRAM + "' '" + file + "' --out '" + out.folder + "' " + options,
              out_root() + "/" + tag + ".log");
    out.exit_status = status;
    out.messages = messages;
    const std::string result = out.folder + "/result.json";
    if (fs::exists(result)) out.result = nlohmann::json::parse(read_text(result));
    return out;
}

/// Runs a shipped scenario, with lines replaced (see scenario_text).
inline run_output run(const std::string& name, const std::map<std::string, std::string>& replace = {},
                      const std::string& tag_suffix = "", const std::string& append = "") {
    return run_text(scenario_text(name, replace, append), name + tag_suffix);
}

}  // namespace scenario_runner
