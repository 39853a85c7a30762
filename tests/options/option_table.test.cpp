// The option table (include/aancf/options/option_table.hpp): one entry declares an option for the command line, the
// scenario reader, run.json's "parameters" and docs/PARAMETERS.md. A test-only table shows an entry reaching all
// four; the mesh options' table keeps the messages the programs and aancf-run print, and docs/PARAMETERS.md lists
// each of its options with the table's unit and range.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "option_table.hpp"
#include "falling_cable_model.hpp"
#include "program_options.hpp"
#include "taut_pulse_model.hpp"
#include <aancf/scenario/read_scenario.hpp>

namespace {

using aancf_program::option_table;

/// The test's own options: not an option of any program.
struct test_knobs {
    double drag_coefficient = 1.5;
    int layers = 3;
    std::string shape = "round";
};

option_table<test_knobs> knob_table() {
    option_table<test_knobs> t;
    t.add("drag-coefficient", "drag_coefficient", &test_knobs::drag_coefficient, "-", "the test's drag coefficient")
        .range(0, 10, true, false, true, "in (0, 10]");
    t.add("layers", "layers", &test_knobs::layers, "-", "the test's layers")
        .range(1, 8, false, false, true, "in [1, 8]");
    t.add("shape", "shape", &test_knobs::shape, "-", "round | flat").one_of({"round", "flat"});
    return t;
}

/// Parses `args` as a program's command line with the table's options.
void parse(const option_table<test_knobs>& table, test_knobs& k, std::vector<std::string> args) {
    CLI::App app{"test"};
    table.add_to(app, k);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app.parse(reversed);
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

std::string parameters_doc() {
    std::ifstream in(AANCF_PARAMETERS_DOC);
    REQUIRE(in);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

TEST_CASE("An option table entry: on the command line, in --help, refused out of range naming it", "[options]") {
    const auto table = knob_table();
    test_knobs k;
    parse(table, k, {"--drag-coefficient", "2.5", "--layers", "4", "--shape", "flat"});
    CHECK(k.drag_coefficient == 2.5);
    CHECK(k.layers == 4);
    CHECK(k.shape == "flat");
    table.validate(k);
    CLI::App app{"test"};
    table.add_to(app, k);
    const std::string help = app.help();
    CHECK(help.find("--drag-coefficient") != std::string::npos);
    CHECK(help.find("the test's drag coefficient") != std::string::npos);

    test_knobs bad;
    parse(table, bad, {"--drag-coefficient", "11"});
    CHECK(message_of([&] { table.validate(bad); }) == "--drag-coefficient must be in (0, 10], got 11");
    parse(table, bad, {"--drag-coefficient", "nan"});
    CHECK(message_of([&] { table.validate(bad); }) == "--drag-coefficient must be in (0, 10], got nan");
    test_knobs wrong_layers;
    parse(table, wrong_layers, {"--layers", "9"});
    CHECK(message_of([&] { table.validate(wrong_layers); }) == "--layers must be in [1, 8], got 9");
    test_knobs wrong_shape;
    parse(table, wrong_shape, {"--shape", "square"});
    CHECK(message_of([&] { table.validate(wrong_shape); }) == "--shape must be round or flat, got square");
}

TEST_CASE("An option table entry in a scenario: the key is read; a bad value names file, line and key", "[options]") {
    const auto table = knob_table();
    const auto read = [&](const std::string& text, test_knobs& k) {
        aancf::scenarios::read_option_section(
            text, "knobs.toml", "knobs", table.bind(k),
            [&](const aancf_program::option_spelling& spell) { table.validate(k, spell); });
    };
    test_knobs k;
    read("[knobs]\ndrag_coefficient = 2.5\nlayers = 4\nshape = \"flat\"\n", k);
    CHECK(k.drag_coefficient == 2.5);
    CHECK(k.layers == 4);
    CHECK(k.shape == "flat");
    test_knobs integer_number;
    read("[knobs]\ndrag_coefficient = 2\n", integer_number);  // TOML's integer is a number too
    CHECK(integer_number.drag_coefficient == 2);

    const auto refusal = [&](const std::string& text) {
        test_knobs bad;
        try {
            read(text, bad);
        } catch (const aancf::scenarios::scenario_error& e) {
            return std::string(e.what()) + " | " + e.key() + " | " + std::to_string(e.line());
        }
        return std::string("(no error)");
    };
    CHECK(refusal("[knobs]\nlayers = 2\ndrag_coefficient = 11.0\n") ==
          "knobs.toml:3: knobs.drag_coefficient must be in (0, 10], got 11 | knobs.drag_coefficient | 3");
    CHECK(refusal("[knobs]\n\n\nlayers = 9\n") ==
          "knobs.toml:4: knobs.layers must be in [1, 8], got 9 | knobs.layers | 4");
    CHECK(refusal("[knobs]\ndrag_coefficient = \"big\"\n")
              .find("knobs.toml:2: knobs.drag_coefficient must be a number, got ") == 0);
    CHECK(refusal("[knobs]\ndrag = 1.0\n")
              .find("knobs.toml:2: knobs.drag is not a key of [knobs] (it takes "
                    "drag_coefficient, layers, shape)") == 0);
}

TEST_CASE("An option table entry in run.json's parameters", "[options]") {
    const auto table = knob_table();
    test_knobs k;
    k.drag_coefficient = 0.25;
    nlohmann::json parameters = {{"elements", 6}};
    table.to_json(k, parameters);
    CHECK(parameters.dump() == R"({"drag_coefficient":0.25,"elements":6,"layers":3,"shape":"round"})");
    // the mesh options' l_max may be inf (the preset's), which JSON has not: "inf"
    aancf_program::mesh_options m;
    m.l_max = std::numeric_limits<double>::infinity();
    nlohmann::json mesh;
    m.to_json(mesh);
    CHECK(mesh["l_max"] == "inf");
    CHECK(mesh.size() == aancf_program::mesh_options::table().entries().size());
}

TEST_CASE("An option table entry in docs/PARAMETERS.md: the doc check finds it missing, then listed", "[options]") {
    const auto table = knob_table();
    const std::string doc = parameters_doc();
    const auto missing = table.undocumented(doc);
    REQUIRE(missing.size() == 3);
    CHECK(missing[0].find("--drag-coefficient | - | (0, 10]") == 0);
    CHECK(missing[1].find("--layers | - | integer in [1, 8]") == 0);
    CHECK(missing[2].find("--shape | - | `round`, `flat`") == 0);
    const std::string listed = doc +
                               "\n| option | unit | range | default | meaning |\n|---|---|---|---|---|\n"
                               "| `--drag-coefficient` | - | (0, 10] | 1.5 | the test's |\n"
                               "| `--layers` | - | integer in [1, 8] | 3 | |\n"
                               "| `--shape` | - | `round`, `flat` | `round` | |\n";
    CHECK(table.undocumented(listed).empty());
    // a row of another unit or range is not the option's
    CHECK(table.undocumented(doc + "\n| `--drag-coefficient` | m | (0, 10] | 1.5 | |\n").size() == 3);
}

TEST_CASE("docs/PARAMETERS.md lists every option of the tables with the table's unit and range", "[options]") {
    const std::string doc = parameters_doc();
    auto missing = aancf_program::mesh_options::table().undocumented(doc);
    for (const auto& m : aancf_program::program_option_table().undocumented(doc)) missing.push_back(m);
    for (const auto& m : falling_cable_model::table().undocumented(doc)) missing.push_back(m);
    for (const auto& m : taut_pulse_model::table().undocumented(doc)) missing.push_back(m);
    std::string lines;
    for (const auto& m : missing) lines += m + "\n";
    INFO("not in docs/PARAMETERS.md as the tables declare them:\n" << lines);
    CHECK(missing.empty());
    CHECK(aancf_program::mesh_options::table().entries().size() == 28);
    CHECK(aancf_program::program_option_table().entries().size() == 36);  // with --quiet
    CHECK(falling_cable_model::table().entries().size() == 3);            // support, initial velocity (2)
    CHECK(taut_pulse_model::table().entries().size() == 3);               // prestretch, pulse (2)
}

TEST_CASE("The mesh options' messages: the command line's names, a scenario's keys", "[options]") {
    aancf_program::mesh_options m;
    m.phi_min = 0.7;
    CHECK(message_of([&] { m.validate(); }) == "--phi-min must be less than --phi-max (0.6), got 0.7");
    m = {};
    m.estimator = "recovery";
    m.divide_above = 1e-3;
    m.merge_below = 2e-3;
    CHECK(message_of([&] { m.validate(); }) == "--merge-below must be less than --divide-above (0.001), got 0.002");
    m = {};
    m.check_interval = -1;
    CHECK(message_of([&] { m.validate(); }) ==
          "--check-interval must be non-negative and finite (0: every --check-every steps), got -1");
    const auto scenario_message = [](const std::string& adaptivity) {
        const std::string text =
            "[cable]\nlength = 1.0\nelements = 4\nEA = 1e6\nEI = 1.0\nrhoA = 1.0\n"
            "[[support]]\nat = \"start\"\ntype = \"clamped\"\n"
            "[analysis]\ntype = \"dynamic\"\nt_end = 0.1\ndt = 0.01\n[adaptivity]\n" +
            adaptivity;
        return message_of([&] { aancf::scenarios::read_scenario(text, "a.toml"); });
    };
    CHECK(scenario_message("phi_min = 0.7\n") ==
          "a.toml:15: adaptivity.phi_min must be less than adaptivity.phi_max (0.6), got 0.7");
    CHECK(scenario_message("estimator = \"recovery\"\n\nmerge_below = -1.0\n") ==
          "a.toml:17: adaptivity.merge_below must be non-negative and finite (0: adaptivity.divide_above / "
          "adaptivity.coarsening_margin), got -1");
    CHECK(scenario_message("check_every = 0\n") == "a.toml:15: adaptivity.check_every must be >= 1, got 0");
}

TEST_CASE("The shared options' checks: of two bad options, the one the programs always named", "[options]") {
    aancf_program::program_parameters p;
    p.integrator.newton = "quasi";
    p.cable.length = 0;
    CHECK(message_of([&] { p.validate(); }) == "--length must be positive and finite, got 0");
    p.cable.length = 1;
    p.cable.axial_points = 0;
    p.cable.dim = 4;
    CHECK(message_of([&] { p.validate(); }) == "--dim must be 2 (planar) or 3 (spatial), got 4");
    p.cable.dim = 2;
    CHECK(message_of([&] { p.validate(); }) == "--axial-points must be in [1, 64], got 0");
    p.cable.axial_points = 5;
    CHECK(message_of([&] { p.validate(); }) == "--newton must be full or modified, got quasi");
}

TEST_CASE("The output times: a snapshot on the grid lands on the grid's time, t_end is the last", "[options]") {
    aancf_program::program_parameters p;
    p.integrator.t_end = 1.0;
    p.output.output_every = 0.01;
    // 35 * 0.01 is 0.35000000000000003, one ulp above the double nearest 0.35: the snapshot at 0.35 is that grid
    // time (a run that landed on 0.35 would take its last step an ulp shorter than without the snapshot)
    REQUIRE(35 * 0.01 != 0.35);
    p.output.snapshots = {0.35, 0.355, 1.0};
    const std::vector<double> times = aancf_program::output_times(p);
    REQUIRE(times.size() == 102);  // the 101 grid times and the snapshot 0.355, which is none of them
    CHECK(times[35] == 35 * 0.01);
    CHECK(times[36] == 0.355);
    CHECK(times[37] == 36 * 0.01);
    CHECK(times.back() == 1.0);
    // without the snapshots the grid's times are the same to the bit
    p.output.snapshots = {};
    std::vector<double> grid = aancf_program::output_times(p);
    grid.insert(grid.begin() + 36, 0.355);
    CHECK(grid == times);
}
