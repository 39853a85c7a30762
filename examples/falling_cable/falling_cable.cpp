/// falling_cable: the paper's benchmark (THEORY.md section 5) from the command line.
///
///     falling_cable --mesh uniform --elements 36 --support clamped --t-end 3 --dt 2.5e-4 --out out/uniform36
///
/// Writes history.csv, events.csv, snapshots.csv, curvature.csv, shape.csv (probes.csv with --probes) and
/// run.json into --out (examples/common/program.hpp lists them and the exit statuses; docs/PARAMETERS.md
/// every option). Bad options exit with status 2 and a message naming the option and value, before
/// anything is written.
#include "falling_cable_model.hpp"
#include "program.hpp"

int main(int argc, char** argv) { return aancf_program::run_program<falling_cable_model>(argc, argv); }
