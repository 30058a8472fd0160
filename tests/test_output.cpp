// Result files: CSV and JSON content, the JSON writer, and all-or-nothing writes.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/json_writer.hpp"
#include "app/output.hpp"
#include "app/vtk_output.hpp"

#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

// Files in the directory whose name ends in ".tmp".
long temporaries_in(const std::filesystem::path& directory) {
    long count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        count += entry.path().extension() == ".tmp";
    return count;
}

RunSummary example_summary() {
    RunSummary s;
    s.scene = "plate \"A\"";
    s.ok = false;
    s.message = "step 3, t = 0.1 s: something";
    s.masters = 36;
    s.slaves = 60;
    s.spacing = 2.0;
    s.cells[0] = 5;
    s.cells[1] = 4;
    s.steps = 17;
    s.dt = 0.1 / 3.0;
    s.dt_stable = 0.04;
    s.safety = 0.9;
    s.rotations = "small";
    s.threads = 2;
    s.duration = 1.0;
    s.energy_rel_error_max = std::numeric_limits<double>::quiet_NaN();
    ProbeSummary tip;
    tip.name = "tip";
    tip.master = 35;
    tip.reference[0] = 10.0;
    tip.displacement[2] = 0.0151;
    tip.first_peak = Peak{0.0151, 2.4};
    tip.half_period = 4.828;
    tip.zero_crossings = 4;
    ProbeSummary corner;
    corner.name = "corner";
    s.probes = {tip, corner};
    return s;
}

} // namespace

TEST_CASE("timeseries.csv has a header row and one row per sample", "[output]") {
    Timeseries timeseries;
    timeseries.columns = {"time", "total", "tip_uz"};
    timeseries.values = {0.0, 1.5, 0.0, 0.1, 1.25, 1.0 / 3.0};
    const std::string csv = timeseries_csv(timeseries);
    CHECK(csv == "time,total,tip_uz\n0,1.5,0\n0.1,1.25,0.3333333333\n");
}

TEST_CASE("summary.json holds every field, round-trip numbers and null for non-finite ones",
          "[output]") {
    const RunSummary s = example_summary();
    const Json json = parse_json(summary_json(s));
    CHECK(json["scene"].string == s.scene);
    CHECK(json["status"].string == "failed");
    CHECK(json["message"].string == s.message);
    CHECK(json["masters"].number == 36);
    CHECK(json["slaves"].number == 60);
    CHECK(json["steps"].number == 17);
    REQUIRE(json["cells"].array.size() == 2);
    CHECK(json["cells"].array[1].number == 4);
    CHECK(json["dt"].number == s.dt); // %.17g reads back exactly
    CHECK(json["rotary_inertia_scaling"].kind == Json::Kind::boolean);
    CHECK(json["energy_rel_error_max"].kind == Json::Kind::null);
    for (const char* key : {"spacing", "dt_stable", "safety", "rotations", "threads", "duration",
                            "wall_s", "master_steps_per_s", "energy_initial"})
        CHECK(json.has(key));
    const Json& tip = json["probes"]["tip"];
    CHECK(tip["master"].number == 35);
    REQUIRE(tip["reference"].array.size() == 3);
    CHECK(tip["reference"].array[0].number == 10.0);
    CHECK(tip["displacement"].array[2].number == 0.0151);
    CHECK(tip["first_peak"]["value"].number == 0.0151);
    CHECK(tip["first_peak"]["time"].number == 2.4);
    CHECK(tip["half_period_s"].number == 4.828);
    CHECK(tip["zero_crossings"].number == 4);
    const Json& corner = json["probes"]["corner"];
    CHECK(corner["first_peak"].kind == Json::Kind::null);
    CHECK(corner["half_period_s"].kind == Json::Kind::null);
}

TEST_CASE("the JSON writer escapes strings and nests objects and arrays", "[output]") {
    JsonWriter json;
    json.begin_object();
    json.key("text").value("a \"quote\", a \\ and a\nnewline\x01");
    json.key("empty").begin_object().end_object();
    json.key("list").begin_array().value(1).value(2.5).null().end_array();
    json.key("inf").value(std::numeric_limits<double>::infinity());
    json.end_object();
    const std::string text = json.str();
    CHECK_THAT(text, Contains("\\u0001"));
    const Json parsed = parse_json(text);
    CHECK(parsed["text"].string == "a \"quote\", a \\ and a\nnewline\x01");
    CHECK(parsed["empty"].object.empty());
    REQUIRE(parsed["list"].array.size() == 3);
    CHECK(parsed["list"].array[1].number == 2.5);
    CHECK(parsed["list"].array[2].kind == Json::Kind::null);
    CHECK(parsed["inf"].kind == Json::Kind::null);

    JsonWriter unclosed;
    unclosed.begin_object();
    CHECK_THROWS(unclosed.str());
}

TEST_CASE("files are written completely and leave no temporaries", "[output]") {
    ScratchDirectory directory;
    const auto out = directory.path() / "nested" / "dir";
    prepare_output_directory(out);
    write_files(out, {{"a.txt", "first"}, {"b.txt", "second"}});
    CHECK(read_text((out / "a.txt").string()) == "first");
    CHECK(read_text((out / "b.txt").string()) == "second");
    CHECK(temporaries_in(out) == 0);
}

TEST_CASE("a failed write replaces no file and leaves earlier results intact", "[output]") {
    ScratchDirectory directory;
    const auto out = directory.path();
    write_files(out, {{"timeseries.csv", "old csv"}, {"summary.json", "old json"}});
    // A second name too long for the file system (255 bytes) fails after the first temporary
    // was written, even for root.
    const std::string too_long(250, 'x');
    CHECK_THROWS_WITH(write_files(out, {{"timeseries.csv", "new csv"}, {too_long, "new json"}}),
                      Contains(too_long) && Contains(std::strerror(ENAMETOOLONG)) &&
                          Contains("untouched"));
    CHECK(read_text((out / "timeseries.csv").string()) == "old csv");
    CHECK(read_text((out / "summary.json").string()) == "old json");
    CHECK(temporaries_in(out) == 0);
}

TEST_CASE("a write onto an existing directory names it and the OS's reason", "[output]") {
    ScratchDirectory directory;
    const auto out = directory.path();
    std::filesystem::create_directory(out / "summary.json");
    write_text((out / "summary.json" / "inside").string(), "kept");
    CHECK_THROWS_WITH(write_files(out, {{"summary.json", "new json"}}),
                      Contains((out / "summary.json").string()) && Contains("cannot replace") &&
                          Contains(std::strerror(EISDIR)));
    CHECK(read_text((out / "summary.json" / "inside").string()) == "kept");
    CHECK(temporaries_in(out) == 0);
    CHECK_THROWS_WITH(check_output_file(out / "summary.json", "-o"),
                      Contains("-o " + (out / "summary.json").string()) &&
                          Contains(std::strerror(EISDIR)));
    CHECK_NOTHROW(check_output_file(out / "new.png", "-o"));
}

TEST_CASE("summary.json says a run stopped by a signal is interrupted", "[output]") {
    RunSummary s = example_summary();
    s.ok = true;
    s.message.clear();
    CHECK(parse_json(summary_json(s))["status"].string == "ok");
    s.interrupted = true;
    CHECK(parse_json(summary_json(s))["status"].string == "interrupted");
}

TEST_CASE("an output directory this process locked again stays usable", "[output]") {
    ScratchDirectory directory;
    const auto out = directory.path() / "out";
    prepare_output_directory(out);
    CHECK_NOTHROW(prepare_output_directory(out, "--vtk")); // --out and --vtk the same folder
    release_output_locks();
    CHECK_NOTHROW(prepare_output_directory(out));
    release_output_locks();
}

TEST_CASE("an output path that cannot be a directory is an input error", "[output]") {
    ScratchDirectory directory;
    write_text(directory.file("plain_file"), "x");
    CHECK_THROWS_WITH(prepare_output_directory(directory.path() / "plain_file"),
                      Contains("--out") && Contains("not a directory"));
    CHECK_THROWS_AS(prepare_output_directory(directory.path() / "plain_file" / "below"),
                    InputError);
}

TEST_CASE("a VTK series removes an earlier, longer series' files past its last one",
          "[output][vtk]") {
    ScratchDirectory directory;
    const auto out = directory.path();
    for (const char* name :
         {"plate_000000.vtp", "plate_000001.vtp", "plate_000002.vtp", "plate_0000003.vtp",
          "other_000005.vtp", "plate_000001.vtu", "plate_x00001.vtp"})
        write_text((out / name).string(), "earlier");
    VtkSeries series(out, "plate");
    series.write(0.0, "frame 0");
    series.finish();
    CHECK(read_text((out / "plate_000000.vtp").string()) == "frame 0");
    for (const char* name : {"plate_000001.vtp", "plate_000002.vtp", "plate_0000003.vtp"})
        CHECK_FALSE(std::filesystem::exists(out / name));
    // Files of another series, kind or name stay.
    for (const char* name : {"other_000005.vtp", "plate_000001.vtu", "plate_x00001.vtp"})
        CHECK(std::filesystem::exists(out / name));
    CHECK_THAT(read_text((out / "plate.pvd").string()), Contains("plate_000000.vtp"));
}
