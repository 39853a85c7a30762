// aancf-run with water and a seabed (THEORY.md section 10): the shipped scenarios wire_in_water.toml,
// cable_pulled_on_seabed.toml and cable_pulled_in_current.toml against their references (the energy balance, the
// submerged weight, Coulomb's pull, with a current's axial drag and in space its lateral slide), the outputs
// reactions.csv, sensors.csv, envelope.csv and history.csv's contact columns, and the refusals of malformed [water]
// and [seabed] tables.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <aancf/model/catenary.hpp>

#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace water_test {

namespace {
using scenario_runner::read_csv;
constexpr double pi = 3.14159265358979323846;
}  // namespace

TEST_CASE("wire_in_water.toml: the energy balance closes with buoyancy and drag; the pins carry its weight",
          "[scenario][water]") {
    const auto run = scenario_runner::run("wire_in_water");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = read_csv(run.folder + "/history.csv");
    REQUIRE(history.header.back() == "load_potential");  // the buoyancy's potential, part of total
    const auto total = history.values("total"), dissipated = history.values("dissipated");
    double drift = 0;
    for (double e : total) drift = std::max(drift, std::abs(e - total.front()));
    // T(q) + U + V + V_loads + W_d (with the added mass's P_m) is constant but for HHT's own dissipation and the
    // trapezoidal rule of W_d's power: measured 2.3e-6 of the energy the drag took (4.8 kJ); 1e-4 leaves room,
    // and a missing term (the buoyancy's potential alone is 3.2 kJ) would be far above it
    CHECK(drift <= 1e-4 * dissipated.back());
    CHECK(dissipated.back() > 4000);  // the drag took most of the 6.6 kJ the wire fell by

    // reactions at the last output time: the pins pull equal and opposite horizontally (to round-off of 56 kN),
    // and carry the submerged weight (rhoA - rho_w A_h) g L up to the inertia of the residual swing (its kinetic
    // energy is 0.3 J of the 6.6 kJ; measured 0.5 %)
    const auto reactions = read_csv(run.folder + "/reactions.csv");
    REQUIRE(reactions.header == std::vector<std::string>{"t", "node", "s", "fx", "fy"});
    const auto& end = reactions.rows[reactions.rows.size() - 2];
    const auto& last = reactions.rows.back();
    REQUIRE(end[0] == last[0]);
    CHECK(std::abs(end[3] + last[3]) <= 1e-8 * std::abs(last[3]));
    const double submerged_weight = (8.0 - 1025.0 * pi * 0.02 * 0.02) * 9.81 * 100.0;
    CHECK(std::abs(end[4] + last[4] - submerged_weight) <= 0.02 * submerged_weight);

    // sensors at s = 0, 25, 50 every output time; the midspan sags most; the envelope's axial force is the
    // largest at the pins of a pure cable hanging (T = H / cos), and positive everywhere (a cable)
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    REQUIRE(sensors.header ==
            std::vector<std::string>{"t", "s", "x", "y", "axial_force", "bending_moment", "seabed_force"});
    CHECK(sensors.rows.size() == 3 * history.rows.size());
    CHECK(sensors.rows.back()[3] < sensors.rows[sensors.rows.size() - 2][3]);
    const auto envelope = read_csv(run.folder + "/envelope.csv");
    REQUIRE(envelope.rows.size() == 21);
    CHECK(envelope.rows.front()[0] == 0.0);
    CHECK(envelope.rows.back()[0] == 100.0);
    for (const auto& row : envelope.rows) {
        CHECK(row[1] <= row[2]);  // min <= max
        CHECK(row[3] == 0.0);     // EI = 0: no moment
        CHECK(row[4] == 0.0);     // no seabed
    }
}

TEST_CASE("cable_pulled_on_seabed.toml: sliding on the ground, the pull is mu_a w L", "[scenario][seabed]") {
    const auto run = scenario_runner::run("cable_pulled_on_seabed");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    // at t = 1 s the pulled end slides at 0.1 m/s (100 times the regularisation's v_s) without acceleration,
    // so the support's pull is the full Coulomb friction on the whole length, 0.5 x 98.1 N/m x 10 m (measured
    // 4e-7 relative; 1e-4 bounds the regularisation's and the element's axial inertia's share)
    const auto reactions = read_csv(run.folder + "/reactions.csv");
    const auto& last = reactions.rows.back();
    REQUIRE(last[0] == 1.0);
    CHECK(last[2] == 10.0);
    CHECK(std::abs(last[3] - 490.5) <= 1e-4 * 490.5);
    // the whole cable lies on the bed, sunk by w / (k d_h) = 0.981 mm (exact for the uniform penetration)
    const auto history = read_csv(run.folder + "/history.csv");
    REQUIRE(history.header.size() >= 2);
    CHECK(history.header[history.header.size() - 2] == "contact_length");
    CHECK(history.header.back() == "touchdown_s");
    CHECK(history.rows.back()[history.column("contact_length")] == Approx(10.0).margin(1e-12));
    CHECK(history.rows.back()[history.column("touchdown_s")] == Approx(10.0).margin(1e-12));
    CHECK(std::abs(history.rows.back()[history.column("tip_y")] + 9.81e-4) <= 1e-9);
}

TEST_CASE("A static cable on the seabed: result.json's reactions and contact, sensors.csv once", "[scenario][seabed]") {
    // the pulled cable's section and bed, at rest, pinned at both ends where it lies
    const std::string text = R"(gravity = [0.0, -9.81]

[cable]
length = 10.0
elements = 10
start = [0.0, -9.81e-4]
EA = 1e7
EI = 10.0
rhoA = 10.0
diameter_hydro = 0.1

[seabed]
height = 0.0
stiffness = 1e6
friction = 0.5

[[support]]
at = "start"
type = "pinned"

[[support]]
at = "end"
type = "pinned"

[analysis]
type = "static"

[output]
sensors = [5.0]
)";
    const auto run = scenario_runner::run_text(text, "seabed_static");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    // it starts in equilibrium (the penetration w / (k d_h) everywhere): the pins carry nothing but the
    // ends' share of the consistent load that the bed does not balance within the solver's tolerance (1e-6 of
    // the 981 N weight bounds both)
    REQUIRE(run.result["reactions"].size() == 2);
    for (const auto& r : run.result["reactions"]) CHECK(std::abs(double(r["force"][1])) <= 1e-6 * 981.0);
    CHECK(double(run.result["contact_length"]) == Approx(10.0).margin(1e-12));
    CHECK(double(run.result["touchdown_s"]) == Approx(10.0).margin(1e-12));
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    REQUIRE(sensors.rows.size() == 1);
    CHECK(sensors.rows[0][0] == 0.0);
    // the bed's force per length balances the weight, rhoA g = 98.1 N/m (the penetration is exact)
    CHECK(std::abs(sensors.rows[0][sensors.column("seabed_force")] - 98.1) <= 1e-6 * 98.1);
}

TEST_CASE("Malformed water and seabed: exit 2 naming the key, nothing written", "[scenario][water]") {
    namespace fs = std::filesystem;
    struct bad_case {
        const char* name;
        std::string scenario;
        std::map<std::string, std::string> replace;
        std::string append;
        std::vector<std::string> message;
    };
    const std::vector<bad_case> cases = {
        {"water_without_gravity", "wire_in_water", {{"gravity", ""}}, "", {"gravity", "is required", "[water]"}},
        {"negative_drag", "wire_in_water", {{"drag_normal", "drag_normal = -1.2"}}, "", {"cable.drag_normal"}},
        {"no_hydro_diameter", "wire_in_water", {{"diameter_hydro", ""}}, "", {"cable.diameter_hydro", "required"}},
        {"drag_without_water", "cable_pulled_on_seabed", {}, "", {"cable.drag_normal", "[water]"}},
        {"bed_above_surface",
         "wire_in_water",
         {},
         "\n[seabed]\nheight = 1.0\nstiffness = 1e6\n",
         {"seabed.height", "below the water's surface"}},
        {"bed_without_stiffness", "cable_pulled_on_seabed", {{"stiffness", ""}}, "", {"seabed.stiffness", "required"}},
        {"unknown_water_key", "wire_in_water", {{"density", "densty = 1025.0"}}, "", {"water.densty", "not a key"}},
        {"descending_current",
         "wire_in_water",
         {{"density", "density = 1025.0\ncurrent = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]"}},
         "",
         {"water.current", "ascending"}},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        std::string text = scenario_runner::scenario_text(c.scenario, c.replace, c.append);
        if (std::string(c.name) == "drag_without_water")
            text.replace(text.find("diameter_hydro"), 0, "drag_normal = 1.0\n");
        const auto run = scenario_runner::run_text(text, std::string("bad_water_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
}

TEST_CASE("mooring_line.toml: the static line against the closed-form elastic catenary on the seabed",
          "[scenario][seabed][water]") {
    // the scenario's statics alone: its dynamic keys dropped, the fairlead held where the catenary puts it
    std::string text = scenario_runner::scenario_text(
        "mooring_line", {{"t_end", ""}, {"dt", ""}, {"output_every", ""}, {"start_from_static", ""}, {"envelope", ""}});
    text.replace(text.find("type = \"dynamic\""), 16, "type = \"static\"");
    const auto run = scenario_runner::run_text(text, "mooring_static");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);

    // the closed form (THEORY.md section 10.5) for the submerged weight (rhoA - rho_w A_h) g on a rigid bed
    const double d = 0.0766, w = (113.35 - 1025.0 * pi * d * d / 4) * 9.81, k = 3.0e6;
    aancf::catenary_line<double> line;
    line.length = 850.0;
    line.axial_stiffness = 7.536e8;
    line.weight_per_length = w;
    const aancf::elastic_catenary<double> exact(line, 800.0, 180.0);
    const auto& reactions = run.result["reactions"];
    REQUIRE(reactions.size() == 2);
    const double H = -double(reactions[0]["force"][0]), V_F = double(reactions[1]["force"][1]);
    const double T_F = std::hypot(double(reactions[1]["force"][0]), V_F);
    INFO("H " << H << " (closed form " << exact.horizontal_tension() << "), T_F " << T_F << " ("
              << exact.fairlead_tension() << "), touchdown " << double(run.result["touchdown_s"]) << " ("
              << exact.touchdown() << ")");
    // the fairlead tension on the spring bed with 40 elements: the closed form's rigid bed differs by the laid
    // line's sinking w/(k d_h) = 4.6 mm over the 180 m height, 3e-5 relative; 1e-4 as the issue asks
    CHECK(std::abs(T_F - exact.fairlead_tension()) <= 1e-4 * exact.fairlead_tension());
    CHECK(std::abs(H - exact.horizontal_tension()) <= 1e-4 * exact.horizontal_tension());
    // the pins balance horizontally (no current, no friction in statics) to the solver's tolerance
    CHECK(std::abs(double(reactions[0]["force"][0]) + double(reactions[1]["force"][0])) <= 1e-8 * H);
    // on the soft bed the contact ends about sqrt(H/(k d_h)) = 1.45 m beyond the rigid touchdown (THEORY.md
    // section 10.5); the 21 m elements place the end of the contact to within a fraction of one (measured 1.1 m): 5 m
    const double lambda = std::sqrt(exact.horizontal_tension() / (k * d));
    CHECK(std::abs(double(run.result["touchdown_s"]) - (exact.touchdown() + lambda)) <= 5.0);
    CHECK(double(run.result["contact_length"]) == Approx(double(run.result["touchdown_s"])).margin(1e-9));
}

TEST_CASE("mooring_line.toml: the surge moves the touchdown point, the envelope holds the static tension",
          "[scenario][seabed][water]") {
    const auto run = scenario_runner::run("mooring_line");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = read_csv(run.folder + "/history.csv");
    const auto touchdown = history.values("touchdown_s");
    const auto [low, high] = std::minmax_element(touchdown.begin(), touchdown.end());
    // a 10 m surge (peak to peak) lifts and lays tens of metres of line (measured: the touchdown point moves over
    // 123 m); a touchdown that stayed where it is, or moved with the fairlead only, stays under 10 m
    CHECK(*high - *low > 10.0);
    const auto envelope = read_csv(run.folder + "/envelope.csv");
    REQUIRE(envelope.rows.size() == 86);
    const auto& fairlead = envelope.rows.back();
    CHECK(fairlead[0] == 850.0);
    // the surge's dynamic tension at the fairlead exceeds the static 674 kN, and the line is never in
    // compression there
    CHECK(fairlead[2] > 674e3);
    CHECK(fairlead[1] > 0);
}

TEST_CASE("wire_in_cross_current.toml: a taut wire in space across a current, the drag's static load",
          "[scenario][water]") {
    const auto run = scenario_runner::run("wire_in_cross_current");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    // the drag per reference length on the straight wire, 1/2 rho_w d_h C_dn U^2; the normal part of the
    // current falls by the square of the wire's slope (5e-4 here), so to 1e-6 relative
    const double f = 0.5 * 1025.0 * 0.04 * 1.2 * 0.2 * 0.2, L = 100.0, stretch = 1.001;
    const auto& reactions = run.result["reactions"];
    REQUIRE(reactions.size() == 2);
    const double pull_z = double(reactions[0]["force"][2]) + double(reactions[1]["force"][2]);
    CHECK(std::abs(pull_z + f * L) <= 1e-6 * f * L);  // the pins hold the current's whole drag
    // neutrally buoyant: nothing vertical, to round-off of the 1e5 N tension
    CHECK(std::abs(double(reactions[0]["force"][1]) + double(reactions[1]["force"][1])) <= 1e-9);
    // the taut string's parabola: the midspan moves f lambda L^2 / (8 H) across (the load per unit of the
    // stretched span D = lambda L is f / lambda); H from the reactions; to the same 1e-6 and the tension's
    // rise by the deflection (EA (8/3) (delta/D)^2 = 4 N of 1e5 N, 4e-5): 1e-4
    const double H = double(reactions[1]["force"][0]);
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    REQUIRE(sensors.rows.size() == 1);
    const double z = sensors.rows[0][sensors.column("z")];
    CHECK(std::abs(z - f * stretch * L * L / (8 * H)) <= 1e-4 * z);
}

namespace {
// cable_pulled_in_current.toml's figures (its header): the submerged weight, the bed's sink, the drag factors
struct pulled_in_current {
    static constexpr double rho_w = 1025.0, d_h = 0.1, g = 9.81, L = 10.0, mu_a = 0.5, mu_l = 1.0, V = 0.1;
    double w_s = (20.0 - rho_w * pi * d_h * d_h / 4) * g;  // 117.23 N/m
    double sink = w_s / (1e6 * d_h);                       // w_s / (k d_h) = 1.172 mm
    double c_t = 0.5 * rho_w * pi * d_h * 0.05;            // 8.0503 kg/m^2
    double c_n = 0.5 * rho_w * d_h * 1.2;                  // 61.5 kg/m^2
    // the rows' linear current at the sunk cable's height h = -20 - sink: u_x = -1 - (h + 40)/40, and in space
    // u_z = -u_x (the rows of spatial_text)
    double current = -1.5 + sink / 40;
    // the pull at t = 2 s: the full axial friction and the axial drag on a = U - V, R = (mu_a w_s + c_t a^2) L
    double pull() const { return (mu_a * w_s + c_t * (current - V) * (current - V)) * L; }
};

/// cable_pulled_in_current.toml in space, in the x-y plane, with the current's rows given the z parts `lateral` x
/// (1, 2) m/s: with lateral = 1 the current is (u_x, 0, -u_x), 1.5 m/s across the cable at the bed.
std::string pulled_in_current_in_space(double lateral) {
    const std::string z0 = std::to_string(1.0 * lateral), z1 = std::to_string(2.0 * lateral);
    return scenario_runner::scenario_text(
        "cable_pulled_in_current",
        {{"gravity", "gravity = [0.0, -9.81, 0.0]"},
         {"elements", "elements = 10\ndim = 3"},
         {"start", "start = [0.0, -20.00117226251175, 0.0]"},
         {"current", "current = [[-40.0, -1.0, 0.0, " + z0 + "], [0.0, -2.0, 0.0, " + z1 + "]]"}});
}
}  // namespace

TEST_CASE("cable_pulled_in_current.toml: sliding against a current, the pull is mu_a w_s L plus the axial drag",
          "[scenario][seabed][water][friction]") {
    const auto run = scenario_runner::run("cable_pulled_in_current");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const pulled_in_current c;
    // at t = 2 s the pulled end slides at V = 0.1 m/s (100 times v_s) without acceleration; the whole cable slides
    // with it, so the friction is full, mu_a w_s L = 586.1 N, and the current's axial drag on the relative velocity
    // a = U - V = -1.6 m/s adds c_t a^2 L = 206.1 N (26 % of the pull; on U alone it would be 181.1 N, 3 % less).
    // The balance holds at t = 2 s but the cable's axial inertia rhoA L dV/dt changes at rhoA L V (2 pi/P)^2 =
    // 12.3 N/s: one time step's offset of the balance is 1.2e-2 N, 1.6e-5 of the pull (measured 2.6e-6); 5e-5
    // bounds three steps of it. The rows' slope moves the current at the sunk height by sink/40 (3e-5 of the
    // drag), which the reference keeps.
    const auto reactions = read_csv(run.folder + "/reactions.csv");
    const auto& last = reactions.rows.back();
    REQUIRE(last[0] == 2.0);
    CHECK(last[2] == 10.0);
    INFO("pull " << last[3] << " N, closed form " << c.pull() << " N");
    CHECK(std::abs(last[3] - c.pull()) <= 5e-5 * c.pull());
    CHECK(last[4] == 0.0);  // the support holds x only
    // the loads are uniform along the cable, so the tension rises linearly from the free end, T(s) = R s / L
    // (the sensors' axial force; measured 1.9e-5 and 1.8e-5 of R above, the step's inertia offset), and the bed
    // carries the submerged weight alone: neither the drag (v_r and t horizontal) nor the friction is vertical
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    REQUIRE(sensors.rows.size() >= 3);
    const std::size_t n = sensors.rows.size(), axial = sensors.column("axial_force"),
                      bed = sensors.column("seabed_force");
    CHECK(std::abs(sensors.rows[n - 3][axial]) <= 1e-6 * c.pull());  // s = 0, the free end
    CHECK(std::abs(sensors.rows[n - 2][axial] - c.pull() / 2) <= 5e-5 * c.pull());
    CHECK(std::abs(sensors.rows[n - 1][axial] - c.pull()) <= 5e-5 * c.pull());
    // the bed's damping on the vertical velocity's round-off (1e-11 m/s) is 1e-8 N/m: 1e-6 relative
    for (std::size_t k = n - 3; k < n; ++k) CHECK(std::abs(sensors.rows[k][bed] - c.w_s) <= 1e-6 * c.w_s);
    const auto history = read_csv(run.folder + "/history.csv");
    CHECK(std::abs(history.rows.back()[history.column("tip_y")] - (-20.0 - c.sink)) <= 1e-9);
    CHECK(history.rows.back()[history.column("contact_length")] == Approx(10.0).margin(1e-12));
}

TEST_CASE("cable_pulled_in_current.toml in space, the current across it: mu_l holds the slide, the pull unchanged",
          "[scenario][seabed][water][friction][spatial]") {
    // the current (u_x, 0, -u_x): 1.5 m/s across the cable at the bed, whose normal drag c_n U^2 = 138 N/m exceeds
    // the lateral friction mu_l w_s = 117.2 N/m: the cable slides sideways at the terminal speed where the drag on
    // the relative velocity balances it, c_n (U - v_l)^2 = mu_l w_s, v_l = U - sqrt(mu_l w_s / c_n) = 0.1193 m/s
    const auto run = scenario_runner::run_text(pulled_in_current_in_space(1.0), "cable_pulled_in_cross_current");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const pulled_in_current c;
    const double across = -c.current, v_l = across - std::sqrt(c.mu_l * c.w_s / c.c_n);
    const auto history = read_csv(run.folder + "/history.csv");
    REQUIRE(history.rows.back()[0] == 2.0);
    const double slide = history.rows.back()[history.column("tip_vz")];
    // from rest it approaches v_l exponentially, with tau = m_tot / (2 c_n (U - v_l)) = 0.165 s (m_tot = rhoA +
    // rho_w A_h C_an = 28.05 kg/m): at 2 s the 5.5 mm/s left at 0.5 s has fallen to 6e-7 m/s, 5e-6 of v_l
    // (measured 5.2e-6); 5e-5. The regularised friction's creep (below v_s) or mu_a in its place would be far off.
    INFO("sideways " << slide << " m/s, terminal " << v_l << " m/s");
    CHECK(std::abs(slide - v_l) <= 5e-5 * v_l);
    // it translates without bending: every sensor at the same z (measured 9e-10 m apart)
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    const std::size_t n = sensors.rows.size(), z = sensors.column("z");
    CHECK(std::abs(sensors.rows[n - 3][z] - sensors.rows[n - 1][z]) <= 1e-6);
    CHECK(std::abs(sensors.rows[n - 2][z] - sensors.rows[n - 1][z]) <= 1e-6);
    // the axial balance does not see the slide: t stays e_x, and the drag's normal and axial parts, like the
    // friction's lateral and axial ones, separate. The pull is the planar closed form's, to its 5e-5 (above), and
    // no support force across (the end is held in x only)
    const auto reactions = read_csv(run.folder + "/reactions.csv");
    REQUIRE(reactions.header == std::vector<std::string>{"t", "node", "s", "fx", "fy", "fz"});
    const auto& last = reactions.rows.back();
    REQUIRE(last[0] == 2.0);
    CHECK(std::abs(last[3] - c.pull()) <= 5e-5 * c.pull());
    CHECK(last[5] == 0.0);
}

TEST_CASE("cable_pulled_in_current.toml: the planar and the in-plane spatial runs agree to round-off propagation",
          "[scenario][seabed][water][friction][spatial]") {
    // the dynamic run with water, a current profile, the bed and its friction, in the plane and in space in the
    // x-y plane (the current's z part zero): the same motion, to what the different arithmetic of the spatial
    // element and the Newton iteration's stopping point leave
    const auto planar = scenario_runner::run("cable_pulled_in_current", {}, "_planar");
    const auto spatial = scenario_runner::run_text(pulled_in_current_in_space(0.0), "cable_pulled_in_current_spatial");
    INFO(planar.messages << spatial.messages);
    REQUIRE(planar.exit_status == 0);
    REQUIRE(spatial.exit_status == 0);
    const auto h2 = read_csv(planar.folder + "/history.csv"), h3 = read_csv(spatial.folder + "/history.csv");
    REQUIRE(h2.rows.size() == 41);
    REQUIRE(h3.rows.size() == h2.rows.size());
    // the bounds per kind of column: positions 1e-9 m and velocities 1e-7 m/s (Newton's increment test,
    // 1e-12 + 3e-13 |q| = 7e-12 m on the positions of a step (|q| = 20 m), is 1.4e-8 m/s on its velocities,
    // gamma/(beta h) times it), energies 1e-6 J (10 times the last printed digit of the largest, the 39 kJ of
    // gravity); measured 0, 1.4e-11 m/s and 1.0e-7 J
    const std::map<std::string, double> bound = {
        {"tip_x", 1e-9},   {"tip_y", 1e-9},          {"tip_vx", 1e-7},         {"tip_vy", 1e-7},
        {"kinetic", 1e-6}, {"strain", 1e-6},         {"gravity", 1e-6},        {"dissipated", 1e-6},
        {"total", 1e-6},   {"load_potential", 1e-6}, {"contact_length", 1e-9}, {"touchdown_s", 1e-9}};
    for (const auto& [name, limit] : bound) {
        double worst = 0;
        for (std::size_t i = 0; i < h2.rows.size(); ++i)
            worst = std::max(worst, std::abs(h2.rows[i][h2.column(name)] - h3.rows[i][h3.column(name)]));
        INFO(name << ": largest difference " << worst);
        CHECK(worst <= limit);
    }
    for (const auto& row : h3.rows) {
        CHECK(row[h3.column("tip_z")] == 0.0);
        CHECK(row[h3.column("tip_vz")] == 0.0);
    }
    // the support's force, from the multiplier, which Newton's increment test resolves to 7e-12 m times the axial
    // stiffness EA/L_e = 1e7 N/m: 7e-5 N per step, carried on by the HHT history (measured 5.3e-5 N of the 792 N);
    // 1e-3 N
    const auto r2 = read_csv(planar.folder + "/reactions.csv"), r3 = read_csv(spatial.folder + "/reactions.csv");
    REQUIRE(r3.rows.size() == r2.rows.size());
    double worst = 0;
    for (std::size_t i = 0; i < r2.rows.size(); ++i) {
        worst = std::max(worst, std::abs(r2.rows[i][3] - r3.rows[i][3]));
        CHECK(r3.rows[i][4] == r2.rows[i][4]);
        CHECK(r3.rows[i][5] == 0.0);
    }
    INFO("largest difference of the pull " << worst << " N");
    CHECK(worst <= 1e-3);
}

namespace {
/// The largest difference of a column between a planar and a spatial CSV file, relative to the column's largest
/// magnitude in the planar one (absolute where that is zero); a value that is empty in one file and not in the
/// other counts as infinite.
double largest_relative_difference(const scenario_runner::csv_table& planar, const scenario_runner::csv_table& spatial,
                                   const std::string& name) {
    const auto a = planar.values(name), b = spatial.values(name);
    if (a.size() != b.size()) return INFINITY;
    double scale = 0, worst = 0;
    for (double v : a)
        if (!std::isnan(v)) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i]) != std::isnan(b[i])) return INFINITY;
        if (!std::isnan(a[i])) worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    return scale > 0 ? worst / scale : worst;
}
}  // namespace

TEST_CASE("mooring_line.toml: its surge in the plane and in space in the vertical plane agree to round-off propagation",
          "[scenario][seabed][water][spatial]") {
    // the catenary start, the static equilibrium on the bed and 5 s of the surge (to the fairlead's 10 m) at 20
    // elements: buoyancy, drag with the added mass of a turning tangent, the bed's contact moving with the touchdown
    // point; in space the same line in the x-y plane (the fairlead free in z: nothing pushes it out of the plane)
    const std::map<std::string, std::string> shorter = {{"elements", "elements = 20"}, {"t_end", "t_end = 5.0"}};
    std::map<std::string, std::string> in_space = shorter;
    in_space["gravity"] = "gravity = [0.0, -9.81, 0.0]";
    in_space["elements"] = "elements = 20\ndim = 3";
    in_space["start"] = "start = [0.0, -200.0, 0.0]";
    in_space["to"] = "to = [800.0, -20.0, 0.0]";
    const auto planar = scenario_runner::run("mooring_line", shorter, "_planar_20");
    const auto spatial = scenario_runner::run("mooring_line", in_space, "_spatial_20");
    INFO(planar.messages << spatial.messages);
    REQUIRE(planar.exit_status == 0);
    REQUIRE(spatial.exit_status == 0);
    // Every column of history.csv, reactions.csv, sensors.csv and envelope.csv to 1e-7 of its largest magnitude:
    // the two runs differ by the round-off of the spatial element's arithmetic, which each step's Newton iteration
    // may stop on at a different iterate within its increment test, 1e-12 + 3e-13 |q| = 2.4e-10 m (|q| = 810 m).
    // That is 5e-8 m/s on the velocities (gamma/(beta h) times it, 1.5e-8 of the fairlead's 3.1 m/s) and, through
    // the axial stiffness EA/L_e = 1.8e7 N/m, 4e-3 N on the multipliers (4e-9 of the 1.2 MN support force), the
    // loosest two. Measured at most 3e-11 (the support's fx), 2e-11 (tip_vx), the rest near the printed digits.
    for (const char* file : {"history.csv", "reactions.csv", "sensors.csv", "envelope.csv"}) {
        const auto a = read_csv(planar.folder + "/" + file), b = read_csv(spatial.folder + "/" + file);
        REQUIRE(a.rows.size() > 1);
        REQUIRE(b.rows.size() == a.rows.size());
        for (const auto& name : a.header) {
            const double difference = largest_relative_difference(a, b, name);
            INFO(file << " " << name << ": " << difference);
            CHECK(difference <= 1e-7);
        }
    }
    // out of the plane nothing at all: the z columns are zero to the last bit
    const auto history = read_csv(spatial.folder + "/history.csv");
    for (const char* name : {"tip_z", "tip_vz"})
        for (double v : history.values(name)) CHECK(v == 0.0);
    for (double v : read_csv(spatial.folder + "/reactions.csv").values("fz")) CHECK(v == 0.0);
    for (double v : read_csv(spatial.folder + "/sensors.csv").values("z")) CHECK(v == 0.0);
    // and the surge did move the touchdown point (a comparison of two runs that stood still would say little):
    // measured 97 m in the 5 s
    const auto touchdown = history.values("touchdown_s");
    const auto [low, high] = std::minmax_element(touchdown.begin(), touchdown.end());
    CHECK(*high - *low > 5.0);
}

}  // namespace water_test
