/// taut_pulse: a transverse pulse on a pre-stretched cable (taut_pulse_model.hpp) from the command
/// line, with the mesh, adaptivity, integrator and output options of falling_cable (the shared layer in
/// examples/common/; docs/PARAMETERS.md lists every option).
///
///     taut_pulse --mesh uniform --elements 48 --t-end 0.1 --dt 2.5e-5 --probes 0.75,1.5,2.25 --out out/pulse48
///
/// Writes falling_cable's files (the tip being the right end) and probes.csv (t,s,x,y).
#include "program.hpp"
#include "taut_pulse_model.hpp"

int main(int argc, char** argv) { return aancf_program::run_program<taut_pulse_model>(argc, argv); }
