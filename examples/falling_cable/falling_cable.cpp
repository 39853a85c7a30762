/// falling_cable: the paper's benchmark (THEORY.md section 5) from the command line.
///
///     falling_cable --mesh uniform --elements 36 --support clamped --t-end 3 --dt 2.5e-4 --out out/uniform36
///
/// Writes history.csv, events.csv, snapshots.csv, curvature.csv and run.json into --out (see
/// falling_cable_study.hpp). Bad options exit with status 2 and a message naming the option and value,
/// before anything is written; a run that fails keeps what it wrote and exits with status 1.
#include <CLI/CLI.hpp>

#include <iostream>

#include "falling_cable_study.hpp"

int main(int argc, char** argv) {
    falling_cable::scenario s;
    CLI::App app{"aancf falling_cable: the paper's falling-cable benchmark (SI units)"};
    app.add_option("--mesh", s.mesh, "uniform | adaptive")->capture_default_str();
    app.add_option("--elements", s.elements, "number of (initial) elements")->capture_default_str();
    app.add_option("--support", s.support, "condition at x = 0: clamped | pinned")->capture_default_str();
    app.add_option("--t-end", s.t_end, "end time [s]")->capture_default_str();
    app.add_option("--dt", s.dt, "time step [s]")->capture_default_str();
    app.add_option("--alpha", s.alpha, "HHT alpha in [-1/3, 0]")->capture_default_str();
    app.add_option("--length", s.length, "cable length [m]")->capture_default_str();
    app.add_option("--diameter", s.diameter, "cable diameter [m]")->capture_default_str();
    app.add_option("--youngs-modulus", s.youngs_modulus, "Young's modulus [Pa]")->capture_default_str();
    app.add_option("--density", s.density, "density [kg/m^3]")->capture_default_str();
    app.add_option("--damping", s.damping, "Kelvin-Voigt damping coefficient C [s]")->capture_default_str();
    app.add_option("--gravity", s.gravity, "gravitational acceleration along -y [m/s^2]")->capture_default_str();
    app.add_option("--axial-strain", s.axial_strain, "green | engineering")->capture_default_str();
    app.add_option("--curvature", s.curvature, "geometric | material")->capture_default_str();
    app.add_option("--axial-points", s.axial_points, "Gauss points of the axial term")->capture_default_str();
    app.add_option("--bending-points", s.bending_points, "Gauss points of the bending term")->capture_default_str();
    app.add_option("--newton", s.newton, "full | modified (keep the factorisation while it converges fast)")
        ->capture_default_str();
    app.add_option("--merge", s.merge, "adaptive mesh: plain | continuity (continuity-optimised merge)")
        ->capture_default_str();
    app.add_option("--phi-max", s.phi_max, "adaptive: divide when |bending angle| > phi-max [rad]")->capture_default_str();
    app.add_option("--phi-min", s.phi_min, "adaptive: merge when |phi_i + phi_i+1| < phi-min [rad]")->capture_default_str();
    app.add_option("--l-max", s.l_max, "adaptive: longest merged element [m]")->capture_default_str();
    app.add_option("--delta0", s.delta0, "continuity merge: bound on the position jump |dq_d0| [m]")->capture_default_str();
    app.add_option("--delta1", s.delta1, "continuity merge: bound on the slope jump |dq_d1| [-]")->capture_default_str();
    app.add_option("--min-length", s.min_length, "adaptive: shortest element a divide may make [m]")->capture_default_str();
    app.add_option("--max-elements", s.max_elements, "adaptive: most elements a divide may make")->capture_default_str();
    app.add_option("--check-every", s.check_every, "adaptive: run the policy after every N-th step")->capture_default_str();
    app.add_option("--output-every", s.output_every, "output interval of history.csv [s]")->capture_default_str();
    app.add_option("--snapshots", s.snapshots, "snapshot times [s], comma separated (defaults after --t-end are dropped)")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--curvature-samples", s.curvature_samples, "curvature samples per element")->capture_default_str();
    app.add_option("--vtk-every", s.vtk_every, "ParaView frames (vtk/cable.pvd) every DT seconds; 0: none")
        ->capture_default_str();
    app.add_option("--out", s.out, "output folder")->capture_default_str();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    if (app.count("--snapshots") == 0) s.drop_default_snapshots_after_end();
    try {
        s.validate();
    } catch (const std::exception& e) {
        std::cerr << "falling_cable: " << e.what() << '\n';
        return 2;
    }
    try {
        const auto summary = falling_cable::run_scenario(s);
        std::cout << "falling_cable: " << s.mesh << " mesh, " << s.elements << " elements, t = " << s.t_end
                  << " s: tip (" << summary.tip_x << ", " << summary.tip_y << ") m, " << summary.counters.steps
                  << " steps in " << summary.wall_time << " s; output in " << s.out << "/\n";
    } catch (const std::exception& e) {
        std::cerr << "falling_cable: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
