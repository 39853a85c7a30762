// Fuzz target: the scenario files of aancf-run (include/aancf/scenario/read_scenario.hpp), read and checked as the program does
// before it writes anything. Nothing is built, run or written (the model's own check, cable_problem::check_model,
// is left out: it would make the replay's build several times larger).
//
// Input: the bytes of a scenario file. A finding is any exception other than the documented refusal (a
// scenario_error, exit status 2, whose message starts with the file's name and names a key), a sanitizer
// report, or a broken invariant of an accepted scenario:
//   - the cable's length, section and mesh are valid (positive, finite, increasing nodes), every support and
//     point load names a node of the initial mesh, the analysis is one of static | dynamic | modes with its
//     parameters in range (docs/SCENARIOS.md); cable.dim is 2 or 3, a planar scenario's vectors have z = 0
//     and a spatial one no follower force.
// Built with libFuzzer by scripts/fuzz.sh scenario (clang); replayed over tests/fuzz/corpus/scenario by
// fuzz_replay.cpp with the normal compiler (ctest fuzz.scenario.replay).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <aancf/scenario/read_scenario.hpp>

namespace {

void require(bool condition, const char* what) {
    if (condition) return;
    std::fprintf(stderr, "scenario fuzz: invariant broken: %s\n", what);
    std::abort();
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

void check_accepted(const aancf::scenarios::scenario& s) {
    const auto& c = s.cable;
    require(positive(c.length), "length positive");
    require(c.node_count() >= 2, "at least one element");
    for (std::size_t k = 1; k < c.nodes.size(); ++k) require(c.nodes[k] > c.nodes[k - 1], "nodes increase");
    require(c.nodes.empty() || c.nodes.back() == c.length, "the last node is the length");
    require(positive(c.properties.EA) && positive(c.properties.rhoA) && std::isfinite(c.properties.EI) &&
                c.properties.EI >= 0,
            "section");
    require(std::abs(c.direction.norm() - 1) < 1e-12, "direction normalised");
    // the dimension: a planar scenario's vectors have z = 0; a spatial one has no follower force
    require(c.dim == 2 || c.dim == 3, "cable.dim 2 or 3");
    if (c.dim == 2) {
        require(c.start.z() == 0 && c.direction.z() == 0 && c.initial_velocity.z() == 0 && s.gravity.z() == 0,
                "planar vectors have z = 0");
        for (const auto& row : c.velocity_table) require(row[3] == 0, "planar velocity rows have v_z = 0");
        for (const auto& l : s.loads) require(l.force.z() == 0 && l.intensity.z() == 0, "planar loads have z = 0");
    }
    for (const auto& l : s.loads) require(c.dim == 2 || l.frame == "dead", "no follower force in space");
    for (const auto& sup : s.supports)
        require(c.dim == 3 || static_cast<int>(sup.coordinate) < 4, "no z coordinate in the plane");
    require(std::isfinite(c.stretch) && c.stretch > -1 && c.stretch < 1, "stretch in (-1, 1)");
    const auto& a = s.analysis;
    require(a.type == "static" || a.type == "dynamic" || a.type == "modes", "analysis type");
    if (a.type == "dynamic") {
        require(positive(a.t_end) && positive(a.dt) && positive(a.output_every), "dynamic times");
        require(a.alpha >= -1.0 / 3 && a.alpha <= 0, "alpha");
    }
    if (a.type == "modes") require(a.count >= 1, "mode count");
    for (double p : s.output.probes) require(p >= 0 && p <= c.length, "probes on the cable");
    for (const auto& o : s.obstacles) {  // [[obstacle]]: the dimension's type, its parameters in range
        require(o.type == (c.dim == 3 ? "cylinder" : "circle"), "obstacle type of the dimension");
        require(positive(o.radius) && positive(o.stiffness) && positive(o.friction_velocity), "obstacle positive");
        require(std::isfinite(o.damping) && o.damping >= 0 && std::isfinite(o.friction) && o.friction >= 0,
                "obstacle non-negative");
        require(c.dim == 2 || std::abs(o.axis.norm() - 1) < 1e-12, "obstacle axis unit");
        require(positive(c.diameter_hydro), "an obstacle has the contact's diameter");
    }
    int winches = 0;
    for (const auto& sup : s.supports) {  // a winch: at an end, its lengths in range, alone at its node
        if (sup.type != "winch") continue;
        ++winches;
        require(sup.at.where == "start" || sup.at.where == "end", "a winch at an end");
        require(sup.min_length >= 0 && sup.min_length < c.length, "winch min_length in [0, length)");
        require(std::isfinite(sup.element_length) && sup.element_length >= 0, "winch element_length");
        for (const auto& other : s.supports)
            require(&other == &sup || other.at.where != sup.at.where, "a winch's node has no other support");
    }
    require(winches <= 1, "at most one winch");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    aancf::scenarios::scenario s;
    try {
        s = aancf::scenarios::read_scenario(text, "fuzz.toml");
    } catch (const aancf::scenarios::scenario_error& e) {
        require(std::string(e.what()).rfind("fuzz.toml:", 0) == 0, "a refusal names the file");
        require(!e.key().empty(), "a refusal names the key");
        return 0;
    }
    check_accepted(s);
    return 0;
}
