// Arc-length continuation (engine/arc_length.hpp) on the hinged shallow cylindrical roof under
// a central point load (scenes/benchmarks/hinged_roof.toml): its path through the limit point
// and the snap-through against the published one, against load-controlled Newton before the
// limit, every step a timeseries row; and the errors of the arc-length keys.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "app/session.hpp"

#include "engine/arc_length.hpp"
#include "engine/diagnostics.hpp"
#include "engine/newton_static.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

const std::string roof_file = std::string(HMPS_SOURCE_DIR) + "/scenes/benchmarks/hinged_roof.toml";

// Sze, Liu & Lo (2004), Finite Elements in Analysis and Design 40: 1551-1569, section 3.8,
// Table 9a (h = 12.7 mm, 16 x 16 S4R elements on a quarter): P_max = 3000 N; the largest load
// along the path P / P_max = 0.7421 (at W_C = 11.293 mm), the smallest after it 0.1729 (at
// W_C = 19.852 mm).
constexpr double p_max = 3000.0;      // N, the load at load factor 1 (750 N on the quarter)
constexpr double limit_load = 2226.3; // N = 0.7421 x 3000
constexpr double lowest_load = 518.7; // N = 0.1729 x 3000

// The coarse quarter model the tests solve: 9 x 9 masters (spacing 254 / 8), h / dx = 0.4.
const std::vector<std::string> coarse = {"shell.spacing=31.75", "static.arc_length=0.1"};

// The InputError's message of loading the scene text with the overrides.
std::string input_error(const std::string& text, const std::vector<std::string>& overrides) {
    return scene_input_error(text, [&](const std::string& path) { load_scene(path, overrides); });
}

} // namespace

TEST_CASE("the hinged roof's arc-length path passes its limit load within 2 % of Sze et al. "
          "2004 and agrees with load control before it",
          "[arc_length][benchmarks]") {
    Session session(roof_file, coarse);
    const auto start = std::chrono::steady_clock::now();
    session.solve_static();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE(session.static_result()->converged);
    const Timeseries& timeseries = session.record().timeseries();
    const std::vector<double> factor = column(timeseries, "load_factor");
    const std::vector<double> deflection = column(timeseries, "C_uz");
    std::printf("hinged roof, spacing 31.75: %zu arc steps, %lld iterations in %.2f s\n",
                factor.size() - 1, session.static_result()->steps, seconds);

    // The path: up to the limit point, down to the lowest load of the snap-through, up again
    // to P_max, where it ends (load factor exactly 1).
    // The limit point: the first step after which the load falls.
    const auto limit =
        std::adjacent_find(factor.begin(), factor.end(), [](double a, double b) { return b < a; });
    REQUIRE(limit != factor.end());
    const auto lowest = std::min_element(limit, factor.end());
    const double limit_p = *limit * p_max, lowest_p = *lowest * p_max;
    std::printf("  limit load %.1f N at W_C %.2f mm (Sze: %.1f N); lowest %.1f N (Sze: %.1f N)\n",
                limit_p, -deflection[limit - factor.begin()], limit_load, lowest_p, lowest_load);
    CHECK(limit_p == Approx(limit_load).epsilon(0.02));
    CHECK(lowest_p == Approx(lowest_load).epsilon(0.05));
    CHECK(factor.back() == 1.0);
    // The deflection grows all along the path, through the limit point and the snap-through.
    for (std::size_t r = 1; r < deflection.size(); ++r)
        CHECK(deflection[r] < deflection[r - 1]);
    // Past the limit the load falls well below it, and every step stayed short of P_max.
    CHECK(*lowest < 0.4 * *limit);
    CHECK(std::count_if(factor.begin(), factor.end(), [](double f) { return f > 1.0; }) == 0);

    // Before the limit point, the point of the path nearest half the limit load is the
    // equilibrium load-controlled Newton finds at that load.
    const auto half = std::min_element(factor.begin(), limit, [&](double a, double b) {
        return std::abs(a - 0.5 * *limit) < std::abs(b - 0.5 * *limit);
    });
    const Scene scene = load_scene(roof_file, coarse);
    Setup setup = build_setup(scene);
    StaticSettings settings;
    settings.tolerance = scene.static_tolerance;
    settings.load_steps = 2;
    settings.load_scale = *half;
    const StaticResult newton = newton_to_static(setup.model, setup.state, settings);
    REQUIRE(newton.converged);
    double u[3];
    displacement(setup.model, setup.state, setup.probes.front().master, u);
    CHECK(u[2] == Approx(deflection[half - factor.begin()]).epsilon(1e-4));
}

TEST_CASE("arc_length_to_static calls on_increment once per converged step", "[arc_length]") {
    const Scene scene = load_scene(roof_file, coarse);
    Setup setup = build_setup(scene);
    StaticSettings settings;
    settings.tolerance = scene.static_tolerance;
    std::vector<double> factors;
    settings.on_increment = [&](const State&, double load_factor) {
        factors.push_back(load_factor);
    };
    ArcLengthSettings arc;
    arc.first_increment = 0.2;
    arc.max_load_factor = 0.3; // short of the limit: three steps or so
    const StaticResult result = arc_length_to_static(setup.model, setup.state, settings, arc);
    REQUIRE(result.converged);
    REQUIRE(factors.size() >= 2);
    CHECK(factors.back() == 0.3);
    CHECK(factors.front() == Approx(0.2).epsilon(0.1)); // the first step's increment
    for (std::size_t k = 1; k < factors.size(); ++k)
        CHECK(factors[k] > factors[k - 1]); // a stable branch: the load only rises

    // A step budget too small to reach the end: not converged, the steps made reported.
    Setup again = build_setup(scene);
    factors.clear();
    arc.max_increments = 1;
    const StaticResult short_of = arc_length_to_static(again.model, again.state, settings, arc);
    CHECK_FALSE(short_of.converged);
    CHECK(factors.size() == 1);

    // Settings it cannot use.
    for (const auto& [what, edit] :
         std::vector<std::pair<std::string, std::function<void(ArcLengthSettings&)>>>{
             {"first increment", [](ArcLengthSettings& a) { a.first_increment = 0.0; }},
             {"max_load_factor", [](ArcLengthSettings& a) { a.max_load_factor = -1.0; }},
             {"max_increments", [](ArcLengthSettings& a) { a.max_increments = 0; }}}) {
        ArcLengthSettings bad;
        edit(bad);
        CHECK_THROWS_WITH(arc_length_to_static(again.model, again.state, settings, bad),
                          Contains(what));
    }
    StaticSettings zero_scale = settings;
    zero_scale.load_scale = 0.0;
    CHECK_THROWS_WITH(arc_length_to_static(again.model, again.state, zero_scale, {}),
                      Contains("load_scale"));
    Model unloaded = again.model;
    unloaded.loads.clear();
    CHECK_THROWS_WITH(arc_length_to_static(unloaded, again.state, settings, {}),
                      Contains("no loads"));
}

TEST_CASE("an arc-length solve that stops short exits 3 naming what to change",
          "[arc_length][cli]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("roof.toml");
    write_text(scene, read_text(roof_file));
    struct Case {
        std::vector<std::string> overrides;
        std::string says;
    };
    for (const Case& c :
         std::vector<Case>{{{"static.arc_steps=2"}, "raise static.arc_steps"},
                           {{"static.max_iterations=3"}, "raise static.max_iterations"},
                           {{"static.tolerance=1e-15"}, "lower static.arc_length"}}) {
        std::vector<std::string> arguments = {"run", scene, "--out", directory.file("out"),
                                              "--quiet"};
        for (const std::string& o : coarse) {
            arguments.push_back("--set");
            arguments.push_back(o);
        }
        for (const std::string& o : c.overrides) {
            arguments.push_back("--set");
            arguments.push_back(o);
        }
        const CommandResult result = run_hmps(arguments);
        INFO(result.err);
        CHECK(result.exit_code == 3);
        CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
        CHECK_THAT(result.err,
                   Contains("arc-length") && Contains("at load factor") && Contains(c.says));
        const Json summary = parse_json(read_text(directory.file("out") + "/summary.json"));
        CHECK(summary["static"]["method"].string == "arc_length");
        CHECK_FALSE(summary["static"]["converged"].boolean);
    }
}

TEST_CASE("the arc-length keys refuse what they cannot use", "[arc_length][errors]") {
    const std::string roof = read_text(roof_file);
    const std::string newton = replaced(roof, "method = \"arc_length\"", "method = \"newton\"");
    const std::string bare = replaced(newton, "arc_length = 0.05", "");
    const std::string plain = replaced(bare, "max_load_factor = 1.0", "");
    SECTION("an arc-length key with another method") {
        CHECK_THAT(input_error(newton, {}), Contains("static.arc_length") &&
                                                Contains("only by static.method") &&
                                                Contains("\"newton\""));
        CHECK_THAT(input_error(plain, {"static.arc_steps=10"}),
                   Contains("--set static.arc_steps") && Contains("arc_length"));
    }
    SECTION("load steps with arc length") {
        CHECK_THAT(input_error(roof, {"static.load_steps=4"}),
                   Contains("--set static.load_steps") && Contains("static.arc_length"));
    }
    SECTION("values out of range") {
        CHECK_THAT(input_error(roof, {"static.arc_length=0"}),
                   Contains("--set static.arc_length") && Contains("> 0"));
        CHECK_THAT(input_error(roof, {"static.max_load_factor=-1"}),
                   Contains("--set static.max_load_factor") && Contains("> 0"));
        CHECK_THAT(input_error(roof, {"static.arc_steps=0"}),
                   Contains("--set static.arc_steps") && Contains(">= 1"));
        CHECK_THAT(input_error(roof, {"static.arc_steps=2.5"}),
                   Contains("--set static.arc_steps") && Contains("integer"));
    }
    SECTION("the linear response by arc length") {
        CHECK_THAT(input_error(roof, {"static.linear=true"}),
                   Contains("static.method") && Contains("\"arc_length\" cannot give the linear") &&
                       Contains("\"newton\" with static.linear = true"));
    }
    SECTION("self-contact in an arc-length solve") {
        CHECK_THAT(input_error(roof, {"self_contact.enabled=true"}),
                   Contains("--set self_contact.enabled") && Contains("arc-length") &&
                       Contains("static.method = \"relaxation\""));
    }
    SECTION("an unknown method names arc_length among the choices") {
        CHECK_THAT(input_error(roof, {"static.method=\"riks\""}),
                   Contains("--set static.method") && Contains("\"arc_length\""));
    }
    SECTION("arc-length keys without a static solve") {
        const std::string dynamic = replaced(static_beam_scene, "static = true", "duration = 1.0");
        CHECK_THAT(input_error(dynamic, {"static.max_load_factor=2"}),
                   Contains("--set static.max_load_factor") &&
                       Contains("with scene.static = true"));
    }
}
