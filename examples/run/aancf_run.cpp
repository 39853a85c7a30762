/// aancf-run: any planar or spatial (cable.dim = 3) cable problem from a TOML scenario file,
/// with a static, dynamic or modal analysis; docs/SCENARIOS.md documents every key, the outputs and the exit
/// statuses.
///
///     aancf-run examples/scenarios/cantilever_tip_force.toml --out out/cantilever [--quiet] [--overwrite]
///
/// Writes into --out (default out/<scenario name>): result.json (status, analysis, tip, tip_displacement,
/// load_factor | frequencies and rigid_body_modes, counters, wall times), run.json (the shared program
/// layer's report), configuration.csv (s,x,y,axial_strain,axial_force,curvature,bending_moment of the final
/// configuration; s,x,y,z,... with |kappa| and EI |kappa| in space); for dynamics the files of falling_cable
/// (history.csv, with contact_length,touchdown_s on a seabed and wrap_angle_<k>,contact_force_<k> per obstacle,
/// events.csv, snapshots.csv, curvature.csv, shape.csv, probes.csv, vtk/) through the shared run loop
/// (examples/common); for modes
/// modes.csv (mode,omega,s,x,y; mode,omega,s,x,y,z in space). A malformed scenario exits with status 2 before anything
/// is written.
#include <CLI/CLI.hpp>

#include <aancf/scenario/read_scenario.hpp>

#include <filesystem>
#include <iostream>
#include <string>

#include "scenario_runner.hpp"

namespace aancf_run = aancf::scenarios;

namespace {

using aancf_run::scenario;

/// Parses the command line and the scenario, checks the model, runs, writes result.json. Returns the exit status.
int run(int argc, char** argv) {
    CLI::App app{
        "aancf-run: a planar or spatial cable problem from a TOML scenario file (docs/SCENARIOS.md), SI units"};
    std::string file, out;
    bool quiet = false, overwrite = false;
    app.add_option("scenario", file, "the scenario file (TOML)")->required();
    app.add_option("--out", out, "output folder (default out/<scenario name>)");
    app.add_flag("--quiet", quiet, "no progress display");
    app.add_flag("--overwrite", overwrite, "replace an earlier run (a run.json) in --out");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {
            std::cout << app.help();
            return 0;
        }
        std::cerr << "aancf-run: " << e.what() << "\nRun with --help for more information.\n";
        return 2;
    }
    if (app.count("--out") > 0 && out.empty()) {  // as the other programs refuse it (program_options.hpp)
        std::cerr << "aancf-run: --out must be a folder name, got ''\n";
        return 2;
    }
    if (out.empty()) out = (std::filesystem::path("out") / std::filesystem::path(file).stem()).string();

    scenario s;
    aancf_program::program_parameters p;
    try {
        s = aancf_run::read_scenario_file(file);
        p = aancf_runner::prepare_run(s, file, out, quiet, overwrite);
    } catch (const std::invalid_argument& e) {  // usage_error, scenario_error, the library's refusals
        std::cerr << "aancf-run: " << e.what() << '\n';
        return 2;
    }

    return aancf_runner::run_analysis(s, p, file, out, quiet, overwrite, true);
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
