// Links aancf::scenario from the installed package: reads a scenario from its text and makes the problem it
// describes, and reads a malformed one, whose message must name the file, the line and the key as aancf-run's
// do. Exits 1 on failure.
#include <aancf/assembly/observables.hpp>
#include <aancf/scenario/read_scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include <cmath>
#include <iostream>
#include <string>

int main() {
    const std::string good = R"([cable]
length = 2.0
elements = 8
EA = 1e6
EI = 800.0
rhoA = 78.0

[[support]]
at = "start"
type = "clamped"

[[load]]
type = "point_mass"
at = "end"
mass = 4.0

[analysis]
type = "static"
)";
    const auto s = aancf::scenarios::read_scenario(good, "good.toml");
    const auto cable = aancf::scenarios::make_problem<aancf::ancf_cable_element<double>>(s);
    // 78 kg/m x 2 m of cable and the 4 kg tip mass; a planar clamp holds 3 rows: the position, and the slope's
    // direction (its length, the stretch, stays free)
    const double mass = aancf::total_mass(cable);
    const bool problem_ok =
        std::abs(mass - 160.0) < 1e-12 && cable.constraint_count() == 3 && cable.mesh().element_count() == 8;

    std::string message;
    try {
        aancf::scenarios::read_scenario("[cable]\nlength = 2.0\nelements = 0\n", "bad.toml");
    } catch (const aancf::scenarios::scenario_error& e) {
        message = e.what();
    }
    const std::string expected = "bad.toml:3: cable.elements";
    const bool message_ok = message.rfind(expected, 0) == 0;
    std::cout << "scenario: mass " << mass << " kg, " << cable.constraint_count() << " constraint rows; \"" << message
              << "\"\n";
    return problem_ok && message_ok ? 0 : 1;
}
