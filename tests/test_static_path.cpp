// The load path of a static solve: a timeseries row per converged load increment (load factor,
// energies, probes), static.load_scale, a VTK frame per increment (static.write_increments),
// and the errors of these keys.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/scene.hpp"
#include "app/session.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

// The beam scene with overrides, solved statically in a session.
struct SolvedBeam {
    ScratchDirectory directory;
    std::unique_ptr<Session> session;
    explicit SolvedBeam(const std::vector<std::string>& overrides) {
        write_text(directory.file("beam.toml"), static_beam_scene);
        session = std::make_unique<Session>(directory.file("beam.toml"), overrides);
        session->solve_static();
    }
    const Timeseries& timeseries() const { return session->record().timeseries(); }
    double tip_uz() const { return session->summary().probes.front().displacement[2]; }
};

// The InputError's message of loading the beam scene with the overrides.
std::string input_error(const std::vector<std::string>& overrides,
                        const std::string& scene = static_beam_scene) {
    return scene_input_error(scene,
                             [&](const std::string& path) { Session session(path, overrides); });
}

} // namespace

TEST_CASE("every converged load increment of a static solve is a timeseries row",
          "[static][path]") {
    for (const char* method : {"newton", "relaxation"}) {
        INFO(method);
        const SolvedBeam beam(
            {"static.load_steps=4", std::string("static.method=\"") + method + "\""});
        REQUIRE(beam.session->static_result()->converged);
        const Timeseries& timeseries = beam.timeseries();
        REQUIRE(timeseries.columns.at(1) == "load_factor");
        const std::vector<double> factor = column(timeseries, "load_factor");
        // The reference at load factor 0, then the four increments; the last is the solution.
        REQUIRE(factor == std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0});
        const std::vector<double> uz = column(timeseries, "tip_uz");
        CHECK(uz.back() == beam.tip_uz());
        // A thick beam's deflection is linear in the load to well within 1 %: each row is the
        // equilibrium at its own load, not a copy of the solution.
        for (std::size_t r = 1; r < uz.size(); ++r)
            CHECK(uz[r] == Approx(factor[r] * uz.back()).epsilon(0.01));
        const std::vector<double> bending = column(timeseries, "bending");
        for (std::size_t r = 1; r < bending.size(); ++r)
            CHECK(bending[r] > bending[r - 1]); // the energy grows along the path
    }
}

TEST_CASE("static.load_scale scales the loads and the load factor column", "[static][path]") {
    const SolvedBeam full({"static.load_steps=2"});
    const SolvedBeam reversed({"static.load_steps=2", "static.load_scale=-0.5"});
    REQUIRE(reversed.session->static_result()->converged);
    CHECK(column(reversed.timeseries(), "load_factor") == std::vector<double>{0.0, -0.25, -0.5});
    CHECK(reversed.tip_uz() == Approx(-0.5 * full.tip_uz()).epsilon(0.01));
    CHECK(reversed.tip_uz() > 0.0); // the tip load pointed down, reversed it lifts the tip

    // The linear response: the reference and the response at load_scale.
    const SolvedBeam linear({"static.linear=true", "static.load_scale=2"});
    CHECK(column(linear.timeseries(), "load_factor") == std::vector<double>{0.0, 2.0});
    CHECK(linear.tip_uz() == Approx(2.0 * full.tip_uz()).epsilon(0.01));
}

TEST_CASE("a static solve that stops short ends its path with a nan load factor",
          "[static][path]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    Session session(directory.file("beam.toml"), {"static.max_iterations=1"});
    CHECK_THROWS_AS(session.solve_static(), NumericalFailure);
    const std::vector<double> factor = column(session.record().timeseries(), "load_factor");
    REQUIRE(factor.size() == 2);
    CHECK(factor[0] == 0.0);
    CHECK(std::isnan(factor[1])); // where it stopped: not an equilibrium at any load factor
}

TEST_CASE("a run in time has no load factor column", "[static][path]") {
    const std::string cantilever = source_file("scenes/cantilever.toml");
    ScratchDirectory directory;
    write_text(directory.file("c.toml"), cantilever);
    const Session session(directory.file("c.toml"));
    const std::vector<std::string>& columns = session.record().timeseries().columns;
    CHECK(std::find(columns.begin(), columns.end(), "load_factor") == columns.end());
}

TEST_CASE("static.write_increments writes a VTK frame of every increment", "[static][path][vtk]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    for (const bool increments : {true, false}) {
        const std::string vtk = directory.file(increments ? "vtk_increments" : "vtk_solution");
        const CommandResult result = run_hmps(
            {"run", directory.file("beam.toml"), "--out", directory.file("out"), "--vtk", vtk,
             "--set", "static.load_steps=3", "--set",
             std::string("static.write_increments=") + (increments ? "true" : "false"), "--quiet"});
        INFO(result.err);
        REQUIRE(result.exit_code == 0);
        // The reference, then each increment (timed by its number), or only the solution.
        const std::string pvd = read_text(vtk + "/beam.pvd");
        const std::size_t frames = increments ? 4 : 2;
        CHECK(std::filesystem::exists(vtk + "/beam_00000" + std::to_string(frames - 1) + ".vtp"));
        CHECK_FALSE(std::filesystem::exists(vtk + "/beam_00000" + std::to_string(frames) + ".vtp"));
        if (increments) CHECK_THAT(pvd, Contains("timestep=\"3\""));
        // timeseries.csv: the reference and the three increments either way.
        const std::string csv = read_text(directory.file("out") + "/timeseries.csv");
        CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 4);
        CHECK_THAT(csv, Contains("time,load_factor,"));
    }
}

TEST_CASE("the static path keys refuse what they cannot use", "[static][path][errors]") {
    const std::string dynamic = replaced(static_beam_scene, "static = true", "duration = 1.0");
    SECTION("load_scale without a static solve") {
        CHECK_THAT(input_error({"static.load_scale=2"}, dynamic),
                   Contains("--set static.load_scale") && Contains("with scene.static = true"));
    }
    SECTION("a zero load_scale") {
        CHECK_THAT(input_error({"static.load_scale=0"}), Contains("--set static.load_scale") &&
                                                             Contains("no load") &&
                                                             Contains("non-zero"));
    }
    SECTION("a load_scale that is not a number") {
        CHECK_THAT(input_error({"static.load_scale=\"half\""}),
                   Contains("--set static.load_scale") && Contains("number"));
    }
    SECTION("write_increments without a static solve") {
        CHECK_THAT(input_error({"static.write_increments=true"}, dynamic),
                   Contains("--set static.write_increments") &&
                       Contains("with scene.static = true"));
    }
    SECTION("write_increments not a boolean") {
        CHECK_THAT(input_error({"static.write_increments=1"}),
                   Contains("--set static.write_increments") && Contains("true or false"));
    }
}
