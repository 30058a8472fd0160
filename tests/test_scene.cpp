// The scene reader: the shipped scenes, defaults, every class of input error (each message is
// one line naming the file, line:column, key and what is allowed) and --set overrides.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/parameters.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include <numbers>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

const std::string cantilever = source_file("scenes/cantilever.toml");

struct Attempt {
    std::string path;    // the scene file written
    std::string message; // the InputError's message
};

// Writes the text as a scene file and returns the InputError load_scene (and, with set_up,
// build_setup) throws for it.
Attempt input_error(const std::string& text, const std::vector<std::string>& overrides = {},
                    bool set_up = false) {
    ScratchDirectory directory;
    Attempt attempt{directory.file("scene.toml"), ""};
    write_text(attempt.path, text);
    try {
        const Scene scene = load_scene(attempt.path, overrides);
        if (set_up) build_setup(scene);
        FAIL("no InputError for the scene");
    } catch (const InputError& error) {
        attempt.message = error.what();
    }
    INFO(attempt.message);
    CHECK(attempt.message.find('\n') == std::string::npos);
    return attempt;
}

Scene loaded(const std::string& text, const std::vector<std::string>& overrides = {},
             const std::string& name = "scene.toml") {
    ScratchDirectory directory;
    write_text(directory.file(name), text);
    return load_scene(directory.file(name), overrides);
}

// Checks file:line:col (of the first occurrence of `needle` in the text), the key and "allowed".
void check_located(const Attempt& attempt, const std::string& text, const std::string& needle,
                   const std::string& key) {
    CHECK_THAT(attempt.message, Contains(attempt.path + ":" + position_of(text, needle) + ": "));
    CHECK_THAT(attempt.message, Contains(key));
    CHECK_THAT(attempt.message, Contains("allowed"));
}

} // namespace

TEST_CASE("the cantilever scene reads as the seed's case", "[scene]") {
    const Scene scene = load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml");
    CHECK(scene.name == "cantilever");
    CHECK(scene.duration == 20.0);
    CHECK(scene.size[0] == 10.0);
    CHECK(scene.size[1] == 10.0);
    CHECK(scene.spacing == 0.333);
    CHECK(scene.thickness == 2.0);
    CHECK(scene.material.young == 1.0e6);
    CHECK(scene.material.poisson == 0.4);
    CHECK(scene.material.density == 1000.0);
    CHECK(scene.rotations == Rotations::small);
    CHECK(scene.safety == 0.9);
    REQUIRE(scene.constraints.size() == 1);
    CHECK(scene.constraints[0].kind == ConstraintKind::clamp);
    CHECK(scene.constraints[0].selection.edge == Edge::x_min);
    REQUIRE(std::holds_alternative<CantileverModeStart>(scene.initial));
    CHECK(std::get<CantileverModeStart>(scene.initial).tip_velocity == 0.01);
    REQUIRE(scene.probes.size() == 1);
    CHECK(scene.probes[0].name == "tip");
    CHECK(scene.probes[0].at[0] == 10.0);
    CHECK(scene.probes[0].at[1] == 5.0);
}

TEST_CASE("absent keys take the registry's defaults", "[scene]") {
    const std::string minimal = "[shell]\nsize = [2.0, 1.0]\nspacing = 0.5\nthickness = 0.1\n"
                                "[material]\nyoung = 1e6\npoisson = 0.3\ndensity = 1000.0\n";
    const Scene scene = loaded(minimal, {}, "my_plate.toml");
    CHECK(scene.name == "my_plate"); // the file stem
    CHECK(scene.duration == 10.0);
    CHECK(scene.rotations == Rotations::finite);
    CHECK(scene.theta_max == 0.3);
    CHECK_FALSE(scene.rotary_inertia_scaling); // "auto"
    CHECK_FALSE(scene.static_solve);
    CHECK(scene.shell.kind == GeometryKind::rectangle);
    CHECK(scene.loads.empty());
    CHECK(scene.damping.mass == 0.0);
    CHECK(scene.safety == 0.9);
    CHECK(scene.energy_growth == 0.05);
    CHECK(scene.check_interval == 10);
    CHECK(scene.output_interval == 0.0);
    CHECK(std::holds_alternative<RestStart>(scene.initial));
    CHECK(scene.constraints.empty());
    CHECK(scene.probes.empty());
}

TEST_CASE("the free plate scene reads as a random start with finite rotations", "[scene]") {
    const Scene scene = load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/free_plate.toml");
    CHECK(scene.rotations == Rotations::finite);
    CHECK(scene.constraints.empty());
    REQUIRE(std::holds_alternative<RandomPerturbation>(scene.initial));
    CHECK(std::get<RandomPerturbation>(scene.initial).seed == 7);
}

TEST_CASE("initial conditions read their own keys", "[scene]") {
    SECTION("spin: the axis is normalised and the centre defaults to the plate centre") {
        const Scene scene =
            loaded(replaced(cantilever, "type = \"cantilever_mode\"\namplitude = 0.01",
                            "type = \"spin\"\nrate = 2.0\naxis = [0, 3, 4]"));
        const auto& spin = std::get<SpinStart>(scene.initial);
        CHECK(spin.rate == 2.0);
        CHECK(spin.axis[1] == Approx(0.6));
        CHECK(spin.axis[2] == Approx(0.8));
        CHECK_FALSE(spin.center); // the reference bounding box's centre, found by the setup
    }
    SECTION("uniform") {
        const Scene scene =
            loaded(replaced(cantilever, "type = \"cantilever_mode\"\namplitude = 0.01",
                            "type = \"uniform\"\nvelocity = [1, -2, 3.5]"));
        const auto& uniform = std::get<UniformStart>(scene.initial);
        CHECK(uniform.velocity[1] == -2.0);
        CHECK(uniform.velocity[2] == 3.5);
    }
    SECTION("random: unset amplitudes are zero") {
        const Scene scene =
            loaded(replaced(cantilever, "type = \"cantilever_mode\"\namplitude = 0.01",
                            "type = \"random\"\nseed = 42\nvelocity = 0.5"));
        const auto& random = std::get<RandomPerturbation>(scene.initial);
        CHECK(random.seed == 42);
        CHECK(random.velocity == 0.5);
        CHECK(random.displacement == 0.0);
        CHECK(random.rotation == 0.0);
    }
}

TEST_CASE("a TOML syntax error names the file, line and column", "[scene][errors]") {
    const std::string text = replaced(cantilever, "spacing = 0.333", "spacing = = 0.333");
    const Attempt attempt = input_error(text);
    CHECK_THAT(attempt.message,
               Contains(attempt.path + ":" + position_of(text, "= 0.333", "spacing = =") + ": "));
    CHECK_THAT(attempt.message, Contains("syntax error"));
}

TEST_CASE("an unknown key is rejected with the closest known key", "[scene][errors]") {
    SECTION("a typo in a table") {
        const std::string text = replaced(cantilever, "spacing = 0.333", "spacng = 0.333");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "spacng", "shell.spacng");
        CHECK_THAT(attempt.message, Contains("did you mean shell.spacing"));
    }
    SECTION("an unknown section") {
        const std::string text = replaced(cantilever, "[material]", "[materail]");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "materail", "materail");
        CHECK_THAT(attempt.message, Contains("did you mean material"));
    }
    SECTION("inside a [[constraint]]") {
        const std::string text = replaced(cantilever, "edge = \"x-\"", "egde = \"x-\"");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "egde", "constraint[0].egde");
        CHECK_THAT(attempt.message, Contains("did you mean constraint[0].edge"));
    }
    SECTION("inside a [[probe]]") {
        const std::string text =
            replaced(cantilever, "name = \"tip\"", "name = \"tip\"\nplace = 1");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "place", "probe[0].place");
    }
    SECTION("inside a constraint's box") {
        const std::string text = cantilever + "\n[[constraint]]\ntype = \"free\"\n"
                                              "box = { min = [0, 0], mxa = [1, 1] }\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "mxa", "constraint[1].box.mxa");
        CHECK_THAT(attempt.message, Contains("did you mean constraint[1].box.max"));
    }
}

TEST_CASE("a value of the wrong type is rejected", "[scene][errors]") {
    SECTION("a string where a number is expected") {
        const std::string text = replaced(cantilever, "thickness = 2.0", "thickness = \"2.0\"");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"2.0\"", "shell.thickness");
        CHECK_THAT(attempt.message, Contains("expected a number"));
    }
    SECTION("a number where an integer is expected") {
        const std::string text = cantilever + "[checks]\ninterval = 2.5\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "2.5", "checks.interval");
        CHECK_THAT(attempt.message, Contains("expected an integer"));
    }
    SECTION("a vector of the wrong length") {
        const std::string text = replaced(cantilever, "size = [10.0, 10.0]", "size = [10.0]");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[10.0]", "shell.size");
    }
}

TEST_CASE("an integer is accepted where a number is expected", "[scene]") {
    const Scene scene = loaded(replaced(cantilever, "thickness = 2.0", "thickness = 2"));
    CHECK(scene.thickness == 2.0);
}

TEST_CASE("a value out of range is rejected with the allowed range", "[scene][errors]") {
    struct Case {
        std::string from, to, needle, key, allowed;
    };
    const Case cases[] = {
        {"poisson = 0.4", "poisson = 0.5", "0.5", "material.poisson", "-1 < x < 0.5"},
        {"thickness = 2.0", "thickness = -2.0", "-2.0", "shell.thickness", "> 0"},
        {"safety = 0.9", "safety = 2.5", "2.5", "time.safety", "0.01 <= x <= 2"},
        {"safety = 0.9", "safety = 1e-9", "1e-9", "time.safety", "0.01 <= x <= 2"},
        {"duration = 20.0", "duration = 0", "0", "scene.duration", "> 0"},
        {"size = [10.0, 10.0]", "size = [10.0, -1.0]", "-1.0", "shell.size", "each > 0"},
    };
    for (const Case& c : cases) {
        INFO(c.key);
        const std::string text = replaced(cantilever, c.from, c.to);
        const Attempt attempt = input_error(text);
        CHECK_THAT(attempt.message,
                   Contains(attempt.path + ":" + position_of(text, c.needle, c.to) + ": "));
        CHECK_THAT(attempt.message, Contains(c.key));
        CHECK_THAT(attempt.message, Contains("allowed"));
        CHECK_THAT(attempt.message, Contains(c.allowed));
    }
}

TEST_CASE("inconsistent values are rejected", "[scene][errors]") {
    SECTION("a spacing larger than the plate") {
        const std::string text = replaced(cantilever, "spacing = 0.333", "spacing = 12.0");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "12.0", "shell.spacing");
        CHECK_THAT(attempt.message, Contains("min(shell.size) = 10"));
    }
    SECTION("a probe outside the plate") {
        const std::string text = replaced(cantilever, "at = [10.0, 5.0]", "at = [10.5, 5.0]");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[10.5", "probe[0].at");
        CHECK_THAT(attempt.message, Contains("outside the plate"));
    }
    SECTION("a duplicate probe name") {
        const std::string text = cantilever + "\n[[probe]]\nname = \"tip\"\nat = [1.0, 1.0]\n";
        const Attempt attempt = input_error(text);
        CHECK_THAT(attempt.message,
                   Contains(attempt.path + ":" + position_at(text, text.rfind("\"tip\"")) + ": "));
        CHECK_THAT(attempt.message, Contains("probe[1].name"));
        CHECK_THAT(attempt.message, Contains("duplicate"));
        CHECK_THAT(attempt.message, Contains("allowed"));
    }
    SECTION("a constraint with both edge and box") {
        const std::string text = replaced(cantilever, "edge = \"x-\"",
                                          "edge = \"x-\"\nbox = { min = [0, 0], max = [1, 1] }");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[[constraint]]", "constraint[0]");
        CHECK_THAT(attempt.message, Contains("both edge and box"));
    }
    SECTION("a constraint with neither edge nor box") {
        const std::string text = replaced(cantilever, "edge = \"x-\"", "");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[[constraint]]", "constraint[0]");
        CHECK_THAT(attempt.message, Contains("neither"));
    }
    SECTION("a constraint that selects no master") {
        const std::string text = cantilever + "\n[[constraint]]\ntype = \"free\"\n"
                                              "box = { min = [0.1, 0.1], max = [0.2, 0.2] }\n";
        const Attempt attempt = input_error(text, {}, true);
        CHECK_THAT(
            attempt.message,
            Contains(attempt.path + ":" + position_at(text, text.rfind("[[constraint]]")) + ": "));
        CHECK_THAT(attempt.message, Contains("constraint[1]"));
        CHECK_THAT(attempt.message, Contains("selects no master"));
        CHECK_THAT(attempt.message, Contains("allowed"));
    }
    SECTION("a key the initial type does not use") {
        const std::string text =
            replaced(cantilever, "type = \"cantilever_mode\"", "type = \"rest\"");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "amplitude", "initial.amplitude");
        CHECK_THAT(attempt.message, Contains("not used by initial type \"rest\""));
    }
    SECTION("a box whose min exceeds its max") {
        const std::string text = cantilever + "\n[[constraint]]\ntype = \"free\"\n"
                                              "box = { min = [2, 0], max = [1, 1] }\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[2, 0]", "constraint[1].box.min");
    }
    SECTION("an unknown choice") {
        const std::string text =
            replaced(cantilever, "rotations = \"small\"", "rotations = \"tiny\"");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"tiny\"", "model.rotations");
        CHECK_THAT(attempt.message, Contains("\"small\", \"finite\""));
    }
}

TEST_CASE("a missing required key names its table and the key", "[scene][errors]") {
    SECTION("in a table that is present") {
        const std::string text = replaced(cantilever, "thickness = 2.0", "");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[shell]", "shell.thickness");
        CHECK_THAT(attempt.message, Contains("missing required key"));
    }
    SECTION("in a table that is absent") {
        std::string text = cantilever;
        for (const char* line :
             {"[material]", "young = 1.0e6", "poisson = 0.4", "density = 1000.0"})
            text = replaced(text, line, "");
        const Attempt attempt = input_error(text);
        // No [material] line to point at: the location is the file's start.
        CHECK_THAT(attempt.message,
                   Contains(attempt.path + ":1:1: material.young: missing required key"));
        CHECK_THAT(attempt.message, Contains("allowed"));
    }
    SECTION("required by the initial type") {
        const std::string text = replaced(cantilever, "amplitude = 0.01", "");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[initial]", "initial.amplitude");
        CHECK_THAT(attempt.message, Contains("cantilever_mode"));
    }
}

TEST_CASE("a missing scene file is a clear input error", "[scene][errors]") {
    ScratchDirectory directory;
    const std::string path = directory.file("absent.toml");
    CHECK_THROWS_WITH(load_scene(path), Contains(path) && Contains("no such file"));
    CHECK_THROWS_WITH(load_scene(directory.path().string()), Contains("directory"));
}

TEST_CASE("overrides from --set change values before validation", "[scene][overrides]") {
    SECTION("a number, a bare word as a string, and an array index") {
        const Scene scene = loaded(cantilever, {"shell.spacing=2", "model.rotations=finite",
                                                "constraint[0].type=pin", "probe[0].at=[5, 2.5]"});
        CHECK(scene.spacing == 2.0);
        CHECK(scene.rotations == Rotations::finite);
        CHECK(scene.constraints[0].kind == ConstraintKind::pin);
        CHECK(scene.probes[0].at[0] == 5.0);
        CHECK(scene.probes[0].at[1] == 2.5);
    }
    SECTION("a key absent from the file, in a table absent from the file") {
        const Scene scene = loaded(cantilever, {"checks.interval=3", "output.interval=0.5"});
        CHECK(scene.check_interval == 3);
        CHECK(scene.output_interval == 0.5);
    }
    SECTION("index == length appends an entry") {
        const Scene scene = loaded(cantilever, {"probe[1].name=centre", "probe[1].at=[5,5]"});
        REQUIRE(scene.probes.size() == 2);
        CHECK(scene.probes[1].name == "centre");
        CHECK(scene.probes[1].at[1] == 5.0);
    }
    SECTION("the last override of a key wins") {
        const Scene scene = loaded(cantilever, {"shell.spacing=2", "shell.spacing=1"});
        CHECK(scene.spacing == 1.0);
    }
}

TEST_CASE("errors in overrides name --set and the key", "[scene][overrides][errors]") {
    SECTION("an unknown key") {
        const Attempt attempt = input_error(cantilever, {"shell.spacng=1"});
        CHECK_THAT(attempt.message, Contains("--set shell.spacng"));
        CHECK_THAT(attempt.message, Contains("unknown key"));
        CHECK_THAT(attempt.message, Contains("did you mean shell.spacing"));
    }
    SECTION("an unknown key inside an array entry") {
        const Attempt attempt = input_error(cantilever, {"constraint[0].tpye=pin"});
        CHECK_THAT(attempt.message, Contains("--set constraint[0].tpye"));
        CHECK_THAT(attempt.message, Contains("did you mean constraint[0].type"));
    }
    SECTION("a bad value") {
        const Attempt attempt = input_error(cantilever, {"material.poisson=0.5"});
        CHECK_THAT(attempt.message, Contains(attempt.path + ": --set material.poisson: "));
        CHECK_THAT(attempt.message, Contains("allowed: -1 < x < 0.5"));
    }
    SECTION("a bad choice given as a bare word") {
        const Attempt attempt = input_error(cantilever, {"model.rotations=finit"});
        CHECK_THAT(attempt.message, Contains("--set model.rotations"));
        CHECK_THAT(attempt.message, Contains("\"finit\""));
    }
    SECTION("an index past the end") {
        const Attempt attempt = input_error(cantilever, {"constraint[2].type=pin"});
        CHECK_THAT(attempt.message, Contains("--set constraint[2].type"));
        CHECK_THAT(attempt.message, Contains("allowed: 0 to 1"));
    }
    SECTION("an array of tables without an index") {
        const Attempt attempt = input_error(cantilever, {"probe.at=[1,1]"});
        CHECK_THAT(attempt.message, Contains("--set probe.at"));
        CHECK_THAT(attempt.message, Contains("probe[0]"));
    }
    SECTION("no value") {
        const Attempt attempt = input_error(cantilever, {"shell.spacing"});
        CHECK_THAT(attempt.message, Contains("KEY=VALUE"));
    }
}

TEST_CASE("scenes/README.md embeds the generated key table", "[scene][docs]") {
    const std::string readme = source_file("scenes/README.md");
    const std::string begin = "<!-- keys:begin -->\n", end = "<!-- keys:end -->";
    const std::size_t from = readme.find(begin), to = readme.find(end);
    REQUIRE(from != std::string::npos);
    REQUIRE(to != std::string::npos);
    const std::string block = readme.substr(from + begin.size(), to - from - begin.size());
    CHECK(block == keys_markdown());
}

TEST_CASE("scenes/README.md embeds the generated list of keys per effect", "[scene][docs]") {
    const std::string readme = source_file("scenes/README.md");
    const std::string begin = "<!-- effects:begin -->\n", end = "<!-- effects:end -->";
    const std::size_t from = readme.find(begin), to = readme.find(end);
    REQUIRE(from != std::string::npos);
    REQUIRE(to != std::string::npos);
    const std::string block = readme.substr(from + begin.size(), to - from - begin.size());
    CHECK(block == keys_by_effect_markdown());
    CHECK_THAT(block, Contains("- **live** (") && Contains("`damping.mass`") &&
                          Contains("`load.acceleration`"));
}

TEST_CASE("every bound key reads back the value it was given", "[scene]") {
    // Session::get formats a bound key from its Scene field; that text, given back as an
    // override, must fill the field with the same bits.
    // cloth_drape has obstacles and self-contact, so every bound key but static.* applies;
    // a derived key it does not give (contact.stiffness) has no value to read back.
    const std::string scene_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cloth_drape.toml";
    const Scene scene = load_scene(scene_path);
    for (const KeySpec& spec : scene_key_table().keys) {
        if (!spec.bind.bound() || spec.path.starts_with("static.") ||
            spec.presence == Presence::derived)
            continue;
        INFO(spec.path);
        const std::string text = bound_value_text(spec, scene);
        const Scene again = load_scene(scene_path, {std::string(spec.path) + "=" + text});
        CHECK(bound_value_text(spec, again) == text);
    }
}

TEST_CASE("every registry default is a valid value of its key", "[scene][docs]") {
    // Defaults are parsed as TOML when a key is absent; a scene that omits every defaulted key
    // exercises each of them through the same checks as a written value.
    const std::string minimal = "[shell]\nsize = [2.0, 1.0]\nspacing = 0.5\nthickness = 0.1\n"
                                "[material]\nyoung = 1e6\npoisson = 0.3\ndensity = 1000.0\n";
    for (const char* type : {"rest", "random"})
        CHECK_NOTHROW(loaded(minimal + "[initial]\ntype = \"" + type + "\"\n"));
    CHECK_NOTHROW(loaded(minimal + "[initial]\ntype = \"spin\"\nrate = 1.0\n"));
    for (const KeySpec& spec : scene_key_table().keys) {
        INFO(spec.path);
        CHECK_FALSE(spec.description.empty());
        if (spec.presence == Presence::defaulted) CHECK_FALSE(spec.default_value.empty());
    }
}

TEST_CASE("[render] and [camera] default to a 1280x720, 30 fps movie seen by the orbit camera",
          "[scene][render]") {
    const Scene scene = loaded(cantilever);
    const RenderSettings& render = scene.render;
    CHECK(render.width == 1280);
    CHECK(render.height == 720);
    CHECK(render.fps == 30.0);
    CHECK(render.time_scale == 1.0);
    CHECK(render.png_compression == 1);
    CHECK(render.draw.samples == 1); // multisampling is too slow in software for movies
    CHECK(render.draw.surface);
    CHECK_FALSE(render.draw.masters);
    CHECK(render.draw.colour_field == Field::vertical_displacement);
    CHECK(render.draw.automatic_range);
    CHECK(render.draw.background.r == 1.0f);
    CHECK(render.camera.auto_target);
    CHECK_FALSE(render.camera.look_at);
    CHECK(render.camera.projection == render::Projection::perspective);
}

TEST_CASE("[render] and [camera] keys map onto the renderer's options", "[scene][render]") {
    const Scene scene = loaded(cantilever + R"(
[render]
width = 320
height = 200
fps = 12.5
time_scale = 4
background = [0.0, 0.5, 1.0]
masters = true
directors = false
overlay = false
field = "von_mises"
range = [0.0, 2e3]
director_length = 0.25
samples = 3
png_compression = 6

[camera]
target = [5.0, 5.0, 1.0]
position = [20.0, -10.0, 8.0]
up = [0.0, 0.0, 2.0]
fov = 50
projection = "orthographic"
)");
    const RenderSettings& render = scene.render;
    CHECK(render.width == 320);
    CHECK(render.height == 200);
    CHECK(render.fps == 12.5);
    CHECK(render.time_scale == 4.0);
    CHECK(render.png_compression == 6);
    CHECK(render.draw.background.g == 0.5f);
    CHECK(render.draw.masters);
    CHECK_FALSE(render.draw.directors);
    CHECK_FALSE(render.draw.overlay);
    CHECK(render.draw.colour_field == Field::von_mises);
    CHECK_FALSE(render.draw.automatic_range);
    CHECK(render.draw.range_min == 0.0);
    CHECK(render.draw.range_max == 2e3);
    CHECK(render.draw.director_length == 0.25);
    CHECK(render.draw.samples == 3);
    CHECK_FALSE(render.camera.auto_target);
    CHECK(render.camera.target[2] == 1.0);
    CHECK(render.camera.look_at);
    CHECK(render.camera.position[0] == 20.0);
    CHECK(render.camera.up[2] == 2.0);
    CHECK(render.camera.field_of_view == 50.0);
    CHECK(render.camera.projection == render::Projection::orthographic);

    CHECK_FALSE(loaded(cantilever, {"render.field=none"}).render.draw.colour_field);
    CHECK(loaded(cantilever, {"render.range=auto"}).render.draw.automatic_range);
}

TEST_CASE("bad [render] and [camera] values are located and say what is allowed",
          "[scene][render][errors]") {
    SECTION("an unknown colour field") {
        const std::string text = cantilever + "\n[render]\nfield = \"rainbow\"\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"rainbow\"", "render.field");
        CHECK_THAT(attempt.message, Contains("von_mises") && Contains("none"));
    }
    SECTION("a size out of range") {
        const std::string text = cantilever + "\n[render]\nwidth = 0\n";
        const Attempt attempt = input_error(text);
        CHECK_THAT(attempt.message,
                   Contains(attempt.path + ":" + position_of(text, "0", "width = ")));
        CHECK_THAT(attempt.message, Contains("render.width"));
        CHECK_THAT(attempt.message, Contains("16 <= x <= 8192"));
    }
    SECTION("fps <= 0") {
        const Attempt attempt = input_error(cantilever, {"render.fps=0"});
        CHECK_THAT(attempt.message, Contains("--set render.fps") && Contains("0 < x"));
    }
    SECTION("an empty range") {
        const std::string text = cantilever + "\n[render]\nrange = [1.0, 1.0]\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[1.0, 1.0]", "render.range");
        CHECK_THAT(attempt.message, Contains("min < max"));
    }
    SECTION("a range that is neither \"auto\" nor [min, max]") {
        CHECK_THAT(input_error(cantilever, {"render.range=automatic"}).message,
                   Contains("\"automatic\"") && Contains("\"auto\""));
        CHECK_THAT(input_error(cantilever, {"render.range=[0, 1, 2]"}).message,
                   Contains("[min, max]"));
    }
    SECTION("a background colour component above 1") {
        CHECK_THAT(input_error(cantilever, {"render.background=[1, 2, 0]"}).message,
                   Contains("render.background") && Contains("each 0 <= x <= 1"));
    }
    SECTION("camera.up without camera.position") {
        CHECK_THAT(input_error(cantilever, {"camera.up=[0, 1, 0]"}).message,
                   Contains("camera.up") && Contains("only with camera.position"));
    }
    SECTION("a camera position at its target") {
        CHECK_THAT(input_error(cantilever, {"camera.position=[5, 5, 0]"}).message,
                   Contains("camera.position") && Contains("is the target"));
    }
    SECTION("an up direction along the view") {
        CHECK_THAT(input_error(cantilever, {"camera.position=[5, 5, 10]"}).message,
                   Contains("camera.up") && Contains("parallel"));
    }
    SECTION("a field of view out of range and an unknown projection") {
        CHECK_THAT(input_error(cantilever, {"camera.fov=180"}).message, Contains("1 <= x <= 170"));
        CHECK_THAT(input_error(cantilever, {"camera.projection=fisheye"}).message,
                   Contains("\"perspective\", \"orthographic\""));
    }
}

namespace {

const std::string material = "[material]\nyoung = 1e6\npoisson = 0.3\ndensity = 1000.0\n";
const std::string cylinder = "[shell]\ngeometry = \"cylinder\"\nradius = 1.0\nlength = 2.0\n"
                             "spacing = 0.5\nthickness = 0.05\n" +
                             material;

} // namespace

TEST_CASE("new scene keys read into the scene", "[scene]") {
    SECTION("geometry, placement and rotary inertia") {
        const Scene scene = loaded(cylinder + "[model]\nrotary_inertia_scaling = true\n",
                                   {"shell.angle=90", "shell.rotate_axis=[0, 0, 2]",
                                    "shell.rotate_angle=90", "shell.translate=[1, 2, 3]"});
        CHECK(scene.shell.kind == GeometryKind::cylinder);
        CHECK(scene.shell.angle == Approx(std::numbers::pi / 2));
        CHECK(scene.shell.rotation[1] == Approx(-1.0)); // x -> y: row 0 is (0, -1, 0)
        CHECK(scene.shell.rotation[3] == Approx(1.0));
        CHECK(scene.shell.translate[2] == 3.0);
        CHECK(scene.rotary_inertia_scaling == true);
    }
    SECTION("damping, obstacles, contact and self-contact") {
        const Scene scene = loaded(cylinder + R"(
[damping]
mass = 0.5
strain_rate = 0.001
[[obstacle]]
type = "plane"
point = [0, 0, -2]
normal = [0, 0, 3]
[[obstacle]]
type = "box"
min = [0, 0, 0]
max = [1, 2, 4]
[[obstacle]]
type = "cylinder"
center = [0, 0, 0]
axis = [0, 1, 0]
radius = 0.5
length = 3
[contact]
friction = 0.3
[self_contact]
enabled = true
distance = 0.01
)");
        CHECK(scene.damping.mass == 0.5);
        CHECK(scene.damping.strain_rate == 0.001);
        REQUIRE(scene.obstacles.size() == 3);
        CHECK(scene.obstacles[0].axis[2] == 1.0); // normalised
        CHECK(scene.obstacles[1].center[2] == 2.0);
        CHECK(scene.obstacles[1].half_extent[1] == 1.0);
        CHECK(scene.obstacles[2].half_extent[0] == 1.5);
        CHECK(scene.contact.friction == 0.3);
        CHECK(scene.contact.stiffness == 0.0); // automatic
        CHECK(scene.self_contact.enabled);
        CHECK(scene.self_contact.distance == 0.01);
    }
    SECTION("prescribed motion and a diaphragm") {
        const Scene scene = loaded(cylinder + R"(
[[constraint]]
type = "prescribed"
plane = { point = [2, 0, 0], normal = [1, 0, 0] }
velocity = [0.1, 0, 0]
ramp = { duration = 0.5 }
stop = 2.0
hold = "clamp"
[[constraint]]
type = "diaphragm"
plane = { point = [0, 0, 0], normal = [-1, 0, 0] }
)");
        REQUIRE(scene.constraints.size() == 2);
        CHECK(scene.constraints[0].kind == ConstraintKind::prescribed);
        CHECK(scene.constraints[0].ramp.duration == 0.5);
        CHECK(scene.constraints[0].stop == 2.0);
        CHECK(scene.constraints[0].hold_director);
        CHECK(scene.constraints[1].normal[0] == -1.0);
    }
    SECTION("a static scene") {
        const Scene scene = loaded(replaced(cantilever, "duration = 20.0", "static = true"),
                                   {"static.tolerance=1e-4"});
        CHECK(scene.static_solve);
        CHECK(scene.static_tolerance == 1e-4);
        CHECK(scene.static_max_iterations == 1000000);
        CHECK(scene.static_load_steps == 1);
        CHECK(scene.static_method == StaticMethod::newton);
        CHECK_FALSE(scene.static_linear);
    }
    SECTION("a static scene by relaxation") {
        const Scene scene = loaded(replaced(cantilever, "duration = 20.0", "static = true"),
                                   {"static.method=\"relaxation\""});
        CHECK(scene.static_method == StaticMethod::relaxation);
    }
    SECTION("a static scene in load steps") {
        const Scene scene = loaded(replaced(cantilever, "duration = 20.0", "static = true"),
                                   {"static.load_steps=8"});
        CHECK(scene.static_load_steps == 8);
    }
}

TEST_CASE("keys the chosen geometry or type does not use are errors", "[scene][errors]") {
    SECTION("radius with a rectangle") {
        const std::string text =
            replaced(cantilever, "thickness = 2.0", "thickness = 2.0\nradius = 1");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "radius", "shell.radius");
        CHECK_THAT(attempt.message, Contains("not used by geometry \"rectangle\"") &&
                                        Contains("size, spacing, thickness"));
    }
    SECTION("size with a cylinder") {
        const Attempt attempt = input_error(cylinder, {"shell.size=[1, 1]"});
        CHECK_THAT(attempt.message,
                   Contains("--set shell.size") && Contains("not used by geometry \"cylinder\""));
    }
    SECTION("spacing with a mesh") {
        const std::string text =
            "[shell]\ngeometry = \"mesh\"\nfile = \"m.obj\"\nspacing = 0.1\nthickness = 0.1\n" +
            material;
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "spacing", "shell.spacing");
    }
    SECTION("a normal on a clamp") {
        const std::string text =
            replaced(cantilever, "edge = \"x-\"", "edge = \"x-\"\nnormal = [1, 0, 0]");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "normal", "constraint[0].normal");
        CHECK_THAT(attempt.message, Contains("not used by constraint type \"clamp\""));
    }
    SECTION("a selection on a gravity load") {
        const std::string text =
            cantilever +
            "\n[[load]]\ntype = \"gravity\"\nacceleration = [0, 0, -1]\nedge = \"x+\"\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "edge = \"x+\"", "load[0].edge");
        CHECK_THAT(attempt.message,
                   Contains("not used by load type \"gravity\"") && Contains("acceleration, ramp"));
    }
    SECTION("an obstacle key of another type") {
        const std::string text = cylinder + "[[obstacle]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\n"
                                            "radius = 1\nnormal = [0, 0, 1]\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "normal", "obstacle[0].normal");
    }
    SECTION("contact settings without obstacles") {
        const Attempt attempt = input_error(cylinder, {"contact.friction=0.2"});
        CHECK_THAT(attempt.message,
                   Contains("--set contact.friction") && Contains("no [[obstacle]]"));
    }
    SECTION("an edge on a curved shell") {
        const std::string text = cylinder + "[[constraint]]\ntype = \"clamp\"\nedge = \"x-\"\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"x-\"", "constraint[0].edge");
    }
    SECTION("a 2-D probe on a curved shell") {
        const Attempt attempt = input_error(cylinder + "[[probe]]\nname = \"p\"\nat = [1, 0]\n");
        CHECK_THAT(attempt.message, Contains("probe[0].at") && Contains("[x, y, z]"));
    }
    SECTION("a missing key of the geometry") {
        const std::string text = replaced(cylinder, "length = 2.0\n", "");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[shell]", "shell.length");
        CHECK_THAT(attempt.message, Contains("missing") && Contains("geometry \"cylinder\""));
    }
}

TEST_CASE("new keys out of range or inconsistent are rejected", "[scene][errors]") {
    SECTION("a cylinder angle above 360") {
        const Attempt attempt = input_error(cylinder, {"shell.angle=400"});
        CHECK_THAT(attempt.message, Contains("shell.angle") && Contains("0 < x <= 360"));
    }
    SECTION("a hole wider than the cap") {
        const std::string text = "[shell]\ngeometry = \"sphere_cap\"\nradius = 1\nextent = 30\n"
                                 "hole = 40\nspacing = 0.2\nthickness = 0.01\n" +
                                 material;
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "40", "shell.hole");
    }
    SECTION("a partial azimuth without a hole") {
        const std::string text = "[shell]\ngeometry = \"hemisphere\"\nradius = 1\nazimuth = 90\n"
                                 "spacing = 0.2\nthickness = 0.01\n" +
                                 material;
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "90", "shell.azimuth");
    }
    SECTION("a zero rotation axis") {
        const Attempt attempt = input_error(cylinder, {"shell.rotate_axis=[0, 0, 0]"});
        CHECK_THAT(attempt.message, Contains("shell.rotate_axis") && Contains("zero"));
    }
    SECTION("a negative ramp duration") {
        const Attempt attempt =
            input_error(cantilever + "[[load]]\ntype = \"gravity\"\nacceleration = [0, 0, -1]\n",
                        {"load[0].ramp.duration=-1"});
        CHECK_THAT(attempt.message, Contains("--set load[0].ramp.duration") && Contains(">= 0"));
    }
    SECTION("a load ramp ending before it is complete") {
        const std::string text = cantilever +
                                 "[[load]]\ntype = \"gravity\"\nacceleration = [0, 0, -1]\n"
                                 "ramp = { start = 0.5, duration = 0.25, end = 0.75 }\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "0.75 }", "load[0].ramp.end");
        CHECK_THAT(attempt.message, Contains("0.75 s") && Contains("ramp.start + ramp.duration"));
    }
    SECTION("a negative damping start") {
        const Attempt attempt = input_error(cantilever, {"damping.start=-1"});
        CHECK_THAT(attempt.message, Contains("damping.start") && Contains(">= 0"));
    }
    SECTION("negative damping") {
        const Attempt attempt = input_error(cantilever, {"damping.mass=-1"});
        CHECK_THAT(attempt.message, Contains("damping.mass") && Contains(">= 0"));
    }
    SECTION("rotary_inertia_scaling neither auto nor a bool") {
        const Attempt attempt = input_error(cantilever, {"model.rotary_inertia_scaling=sometimes"});
        CHECK_THAT(attempt.message,
                   Contains("\"sometimes\"") && Contains("\"auto\", true or false"));
    }
    SECTION("a symmetry without a normal or a plane") {
        const std::string text =
            cantilever + "\n[[constraint]]\ntype = \"symmetry\"\nedge = \"y-\"\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[[constraint]]\ntype = \"symmetry\"", "constraint[1]");
        CHECK_THAT(attempt.message, Contains("normal"));
    }
    SECTION("two selections") {
        const std::string text =
            cantilever +
            "\n[[load]]\ntype = \"point\"\nforce = [0, 0, 1]\nat = [1, 1]\nedge = \"x+\"\n";
        const Attempt attempt = input_error(text);
        CHECK_THAT(attempt.message, Contains("load[0]") && Contains("both edge and at"));
    }
    SECTION("box corners of different dimension") {
        const Attempt attempt = input_error(
            cantilever +
            "\n[[constraint]]\ntype = \"free\"\nbox = { min = [0, 0], max = [1, 1, 1] }\n");
        CHECK_THAT(attempt.message, Contains("constraint[1].box.max") && Contains("both [x, y]"));
    }
}

TEST_CASE("a static scene rejects a duration and static keys need a static scene",
          "[scene][errors]") {
    SECTION("static with a duration") {
        const std::string text =
            replaced(cantilever, "duration = 20.0", "duration = 20.0\nstatic = true");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "20.0", "scene.duration");
        CHECK_THAT(attempt.message, Contains("static"));
    }
    SECTION("static keys without a static solve") {
        const Attempt attempt = input_error(cantilever, {"static.tolerance=1e-3"});
        CHECK_THAT(attempt.message,
                   Contains("--set static.tolerance") && Contains("with scene.static = true"));
    }
    SECTION("load steps without a static solve") {
        const Attempt attempt = input_error(cantilever, {"static.load_steps=4"});
        CHECK_THAT(attempt.message,
                   Contains("--set static.load_steps") && Contains("with scene.static = true"));
    }
    SECTION("no load steps") {
        const Attempt attempt = input_error(
            replaced(cantilever, "duration = 20.0", "static = true"), {"static.load_steps=0"});
        CHECK_THAT(attempt.message, Contains("--set static.load_steps") && Contains(">= 1"));
    }
    SECTION("a static method without a static solve") {
        const Attempt attempt = input_error(cantilever, {"static.method=\"newton\""});
        CHECK_THAT(attempt.message,
                   Contains("--set static.method") && Contains("with scene.static = true"));
    }
    SECTION("an unknown static method") {
        const Attempt attempt = input_error(
            replaced(cantilever, "duration = 20.0", "static = true"), {"static.method=\"cg\""});
        CHECK_THAT(attempt.message,
                   Contains("--set static.method") && Contains("newton") && Contains("relaxation"));
    }
    SECTION("the linear response by relaxation") {
        const Attempt attempt =
            input_error(replaced(cantilever, "duration = 20.0", "static = true"),
                        {"static.linear=true", "static.method=\"relaxation\""});
        CHECK_THAT(attempt.message, Contains("--set static.method") && Contains("K0 u = f") &&
                                        Contains("\"newton\" with static.linear = true"));
    }
    SECTION("self-contact in a Newton solve") {
        const Attempt attempt =
            input_error(replaced(cantilever, "duration = 20.0", "static = true"),
                        {"self_contact.enabled=true"});
        CHECK_THAT(attempt.message, Contains("--set self_contact.enabled") &&
                                        Contains("static.method = \"relaxation\""));
    }
    SECTION("a fractional load step count") {
        const Attempt attempt = input_error(
            replaced(cantilever, "duration = 20.0", "static = true"), {"static.load_steps=2.5"});
        CHECK_THAT(attempt.message, Contains("--set static.load_steps") && Contains("integer"));
    }
}

TEST_CASE("errors only the built geometry reveals name the entry or the file", "[scene][errors]") {
    SECTION("a load that selects no master") {
        const std::string text = cantilever + "\n[[load]]\ntype = \"point\"\nforce = [0, 0, 1]\n"
                                              "box = { min = [0.1, 0.1], max = [0.2, 0.2] }\n";
        const Attempt attempt = input_error(text, {}, true);
        CHECK_THAT(attempt.message,
                   Contains(attempt.path + ":" + position_at(text, text.rfind("[[load]]")) + ": "));
        CHECK_THAT(attempt.message,
                   Contains("load[0]") && Contains("selects no master") && Contains("allowed"));
    }
    SECTION("a plane that misses the shell") {
        const Attempt attempt =
            input_error(cylinder + "[[constraint]]\ntype = \"symmetry\"\n"
                                   "plane = { point = [0, 0, 5], normal = [0, 0, 1] }\n",
                        {}, true);
        CHECK_THAT(attempt.message, Contains("constraint[0]") && Contains("selects no master"));
    }
    SECTION("a line load on one master") {
        const Attempt attempt = input_error(
            cantilever + "\n[[load]]\ntype = \"line\"\nforce = [0, 0, 1]\nat = [1, 1]\n", {}, true);
        CHECK_THAT(attempt.message, Contains("load[0]") && Contains("at least 2 masters"));
    }
    SECTION("a missing mesh file names the key and the path") {
        ScratchDirectory directory;
        const std::string path = directory.file("scene.toml");
        const std::string text =
            "[shell]\ngeometry = \"mesh\"\nfile = \"absent.obj\"\nthickness = 0.1\n" + material;
        write_text(path, text);
        const Scene scene = load_scene(path);
        CHECK_THROWS_WITH(
            build_setup(scene),
            Contains(path + ":" + position_of(text, "\"absent.obj\"") + ": shell.file") &&
                Contains(directory.file("absent.obj")) && Contains("no such file"));
    }
    SECTION("a bad OBJ line names the OBJ file and line") {
        ScratchDirectory directory;
        const std::string path = directory.file("scene.toml");
        write_text(path, "[shell]\ngeometry = \"mesh\"\nfile = \"bad.obj\"\nthickness = 0.1\n" +
                             material);
        write_text(directory.file("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
        const Scene scene = load_scene(path);
        CHECK_THROWS_WITH(build_setup(scene), Contains(directory.file("bad.obj") + ":4: ") &&
                                                  Contains("\"4\"") && Contains("allowed"));
    }
}

TEST_CASE("overrides from --set reach the new keys, array entries included", "[scene][overrides]") {
    const std::string text =
        cantilever + "\n[[load]]\ntype = \"line\"\nedge = \"x+\"\nforce = [0, 0, -1]\n";
    const Scene scene =
        loaded(text, {"load[0].ramp.duration=1", "load[0].force=[0, 0, -2]", "load[1].type=gravity",
                      "load[1].acceleration=[0, 0, -9.81]", "damping.mass=0.1",
                      "shell.translate=[0, 0, 1]", "load[0].ramp.end=2.5", "damping.start=0.5"});
    REQUIRE(scene.loads.size() == 2);
    CHECK(scene.loads[0].ramp.duration == 1.0);
    CHECK(scene.loads[0].vector[2] == -2.0);
    CHECK(scene.loads[1].type == LoadKind::gravity);
    CHECK(scene.damping.mass == 0.1);
    CHECK(scene.damping.start == 0.5);
    CHECK(scene.loads[0].ramp.end == 2.5);
    CHECK(std::isinf(scene.loads[1].ramp.end)); // never, by default
    CHECK(scene.shell.translate[2] == 1.0);
    CHECK_THAT(input_error(text, {"load[0].forse=[0, 0, 1]"}).message,
               Contains("did you mean load[0].force"));
}

TEST_CASE("the thick_block scene reads as a [solid] block clamped on its x- face",
          "[scene][solid]") {
    const Scene scene = load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml");
    REQUIRE(scene.solid);
    CHECK(scene.solid->size[0] == 10.0);
    CHECK(scene.solid->size[2] == 2.0);
    CHECK(scene.solid->spacing == 0.5);
    CHECK(scene.material.poisson == 0.4);
    REQUIRE(scene.constraints.size() == 1);
    CHECK(scene.constraints[0].kind == ConstraintKind::clamp);
    CHECK(scene.constraints[0].selection.face == BlockFace::x_min);
    CHECK(std::holds_alternative<CantileverModeStart>(scene.initial));
    REQUIRE(scene.probes.size() == 1);
    CHECK(scene.probes[0].at[2] == 1.0);

    const SolidSetup setup = build_solid_setup(scene);
    CHECK(setup.model.masters == 21 * 21 * 5);
    CHECK(setup.dt == Approx(0.9 * setup.dt_stable));
    CHECK(setup.probes[0].reference[0] == 10.0);
    for (int i : solid_face_masters(setup.model, BlockFace::x_min))
        CHECK(setup.model.fixed[i] == 1);
    CHECK_THROWS_WITH(build_setup(scene), Contains("thick_block.toml: solid: "));
}

TEST_CASE("a [solid] scene's errors name the file, line:column and key, and what is allowed",
          "[scene][solid][errors]") {
    const std::string block = source_file("scenes/thick_block.toml");
    SECTION("both [shell] and [solid]") {
        const std::string text = block + "\n[shell]\nthickness = 1.0\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "[solid]", "solid: the scene has a [shell] too");
    }
    SECTION("neither") {
        const Attempt attempt =
            input_error("[material]\nyoung = 1.0e6\npoisson = 0.3\ndensity = 1000.0\n");
        CHECK_THAT(attempt.message, Contains(attempt.path + ":1:1: shell: missing") &&
                                        Contains("neither [shell] nor [solid]") &&
                                        Contains("allowed"));
    }
    SECTION("a shell key under [solid]") {
        const std::string text = replaced(block, "spacing = 0.5", "spacing = 0.5\nthickness = 2.0");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "thickness = 2.0", "solid.thickness: is a [shell] key");
        CHECK_THAT(attempt.message, Contains("only with [shell]"));
    }
    SECTION("a shell table with [solid]") {
        const std::string text = block + "\n[model]\ndirector_hourglass = true\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "director_hourglass", "model.director_hourglass");
        CHECK_THAT(attempt.message, Contains("only with [shell]"));
    }
    SECTION("a shell entry with [solid]") {
        const std::string text = block + "\n[[load]]\ntype = \"gravity\"\n"
                                         "acceleration = [0.0, 0.0, -9.81]\n";
        const Attempt attempt = input_error(text);
        CHECK_THAT(attempt.message, Contains("load[0]") && Contains("only with [shell]"));
    }
    SECTION("a bad face") {
        const std::string text = replaced(block, "face = \"x-\"", "face = \"w-\"");
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"w-\"", "constraint[0].face");
        CHECK_THAT(attempt.message, Contains("\"z+\""));
    }
    SECTION("a shell selection or constraint type with [solid]") {
        const std::string edge = replaced(block, "face = \"x-\"", "edge = \"x-\"");
        check_located(input_error(edge), edge, "\"x-\"",
                      "constraint[0].edge: is a [shell] selection");
        const std::string pin = replaced(block, "type = \"clamp\"", "type = \"pin\"");
        check_located(input_error(pin), pin, "\"pin\"", "constraint[0].type");
    }
    SECTION("a shell start, a plate point, a spacing above the thickness") {
        const std::string spin = replaced(block, "type = \"cantilever_mode\"\namplitude = 0.01",
                                          "type = \"spin\"\nrate = 1.0");
        check_located(input_error(spin), spin, "\"spin\"", "initial.type");
        const std::string plate = replaced(block, "at = [10.0, 5.0, 1.0]", "at = [10.0, 5.0]");
        check_located(input_error(plate), plate, "[10.0, 5.0]", "probe[0].at");
        const std::string coarse = replaced(block, "spacing = 0.5", "spacing = 2.5");
        check_located(input_error(coarse), coarse, "2.5", "solid.spacing");
    }
    SECTION("a shell quantity as the colour field of a block") {
        const std::string text = block + "\n[render]\nfield = \"membrane_energy_density\"\n";
        const Attempt attempt = input_error(text);
        check_located(attempt, text, "\"membrane_energy_density\"",
                      "render.field: is a shell quantity");
        CHECK_THAT(attempt.message, Contains("\"displacement\" or \"vertical_displacement\""));
        const std::string displacement = block + "\n[render]\nfield = \"displacement\"\n";
        CHECK_NOTHROW(loaded(displacement, {}));
    }
    SECTION("a face with a [shell]") {
        const std::string text = replaced(cantilever, "edge = \"x-\"", "face = \"x-\"");
        check_located(input_error(text), text, "\"x-\"", "constraint[0].face");
    }
}
