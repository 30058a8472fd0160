// The seed's validation case through the user's path: `hmps run scenes/cantilever.toml`
// with --set overrides, judged on summary.json against docs/formulation.md §8.
#include "app_test_support.hpp"

#include <cmath>

using namespace hmps::test;

namespace {

Json run_cantilever(const std::vector<std::string>& overrides) {
    ScratchDirectory out;
    std::vector<std::string> arguments = {"run",
                                          std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml",
                                          "--quiet", "--out", out.path().string()};
    for (const std::string& o : overrides)
        arguments.insert(arguments.end(), {"--set", o});
    const CommandResult result = run_hmps(arguments);
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    return parse_json(read_text(out.file("summary.json")));
}

} // namespace

TEST_CASE("cantilever half period and first peak match the converged model",
          "[cantilever][validation]") {
    // docs/formulation.md §8: half periods 4.848 s and 4.832 s at dx = 1 and 0.5 m, tip peak
    // 0.0151 m.
    const struct {
        const char* spacing;
        double half_period;
    } cases[] = {{"1.0", 4.848}, {"0.5", 4.832}};
    for (const auto& c : cases) {
        const Json summary = run_cantilever({std::string("shell.spacing=") + c.spacing});
        const Json& tip = summary["probes"]["tip"];
        INFO("dx = " << c.spacing);
        CHECK(tip["half_period_s"].number == Approx(c.half_period).epsilon(0.003));
        CHECK(tip["first_peak"]["value"].number == Approx(0.0151).epsilon(0.01));
        CHECK(summary["energy_rel_error_max"].number < 0.01);
    }
}

TEST_CASE("cantilever stable step is 1.06 dx/c", "[cantilever][validation]") {
    const Json summary = run_cantilever({"shell.spacing=0.5", "scene.duration=0.5"});
    const double wave_speed = std::sqrt(1.0e6 / (1000.0 * (1 - 0.4 * 0.4)));
    CHECK(summary["dt_stable"].number / (summary["spacing"].number / wave_speed) ==
          Approx(1.06).epsilon(0.05));
    CHECK(summary["dt"].number == Approx(0.9 * summary["dt_stable"].number));
}

TEST_CASE("small and finite director models agree at the seed's amplitude",
          "[cantilever][validation]") {
    const Json small = run_cantilever({"shell.spacing=0.5", "model.rotations=\"small\""});
    const Json finite = run_cantilever({"shell.spacing=0.5", "model.rotations=\"finite\""});
    REQUIRE(small["rotations"].string == "small");
    REQUIRE(finite["rotations"].string == "finite");
    const Json& a = small["probes"]["tip"];
    const Json& b = finite["probes"]["tip"];
    CHECK(b["half_period_s"].number == Approx(a["half_period_s"].number).epsilon(0.001));
    CHECK(b["first_peak"]["value"].number ==
          Approx(a["first_peak"]["value"].number).epsilon(0.001));
    CHECK(b["displacement"].array[2].number ==
          Approx(a["displacement"].array[2].number).epsilon(0.001));
}

TEST_CASE("a large amplitude stops the small model and runs with the finite one",
          "[cantilever][validation]") {
    // A 3 m/s tip velocity swings the tip by ~4.3 m, slopes ~0.6 rad: past the 0.3 rad bound.
    ScratchDirectory out;
    const std::string scene = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";
    const CommandResult small =
        run_hmps({"run", scene, "--quiet", "--out", out.file("small"), "--set", "shell.spacing=1",
                  "--set", "initial.amplitude=3", "--until", "3"});
    CHECK(small.exit_code == 3);
    CHECK(small.err.find("finite") != std::string::npos);
    const Json failed = parse_json(read_text(out.file("small") + "/summary.json"));
    CHECK(failed["status"].string == "failed");
    const CommandResult finite = run_hmps(
        {"run", scene, "--quiet", "--out", out.file("finite"), "--set", "shell.spacing=1", "--set",
         "initial.amplitude=3", "--set", "model.rotations=finite", "--until", "3"});
    INFO(finite.err);
    CHECK(finite.exit_code == 0);
}
