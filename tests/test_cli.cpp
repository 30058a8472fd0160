// The command line: flag parsing in-process, then the hmps executable end to end (exit codes,
// one-line errors, outputs, all-or-nothing writes). Runs use a coarse cantilever to stay fast.
#include "cli_test_support.hpp"

#include "app/cli.hpp"
#include "app/errors.hpp"
#include "app/output.hpp"
#include "app/parameters.hpp"

#include "render/image.hpp"

#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sys/mount.h>
#include <tuple>
#include <unistd.h>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

std::vector<std::string> csv_header(const std::string& csv) {
    std::vector<std::string> columns;
    std::string column;
    for (char c : csv.substr(0, csv.find('\n'))) {
        if (c == ',')
            columns.push_back(column), column.clear();
        else
            column += c;
    }
    columns.push_back(column);
    return columns;
}

// Files in the directory whose name ends in ".tmp".
long temporaries_in(const std::filesystem::path& directory) {
    long count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        count += entry.path().extension() == ".tmp";
    return count;
}

// A tmpfs mounted on a directory for one test: small enough to fill, or read-only. The tests
// run as root where mount(2) works; elsewhere mounted() is false and the test says it skipped.
class ScratchMount {
  public:
    ScratchMount(const std::string& where, const std::string& options) : where_(where) {
        std::filesystem::create_directories(where);
        mounted_ = ::mount("tmpfs", where.c_str(), "tmpfs", 0, options.c_str()) == 0;
        if (!mounted_) WARN("skipped: cannot mount a tmpfs (" << std::strerror(errno) << ")");
    }
    ~ScratchMount() {
        if (mounted_) ::umount2(where_.c_str(), MNT_DETACH);
    }
    ScratchMount(const ScratchMount&) = delete;
    ScratchMount& operator=(const ScratchMount&) = delete;
    bool mounted() const { return mounted_; }
    // Makes it read-only from now on (remount).
    bool make_read_only() {
        return ::mount("tmpfs", where_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    }

  private:
    std::string where_;
    bool mounted_ = false;
};

// Takes every byte left on the file system of the directory.
void fill_disk(const std::string& directory) {
    std::FILE* filler = std::fopen((directory + "/filler").c_str(), "wb");
    REQUIRE(filler);
    const std::string block(4096, 'x');
    while (std::fwrite(block.data(), 1, block.size(), filler) == block.size() &&
           std::fflush(filler) == 0) {
    }
    std::fclose(filler);
}

// The command with a short cantilever's arguments and the extra ones.
std::vector<std::string> cantilever_command(const std::string& command,
                                            std::vector<std::string> extra) {
    std::vector<std::string> arguments = {command, cantilever_path,    "--set",  "shell.spacing=1",
                                          "--set", "render.samples=1", "--quiet"};
    if (command != "run") arguments.insert(arguments.end(), {"--size", "64x48"});
    if (command != "snapshot") arguments.insert(arguments.end(), {"--until", "0.3"});
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return arguments;
}

} // namespace

TEST_CASE("run options are parsed in any order, in both --flag VALUE and --flag=VALUE form",
          "[cli]") {
    const Command command =
        parse_command_line({"run", "--until=2.5", "scene.toml", "--set", "shell.spacing=1", "--out",
                            "results", "--set=a.b=c", "--threads", "3", "--quiet"});
    REQUIRE(command.kind == CommandKind::run);
    CHECK(command.options.scene == "scene.toml");
    CHECK(command.options.overrides == std::vector<std::string>{"shell.spacing=1", "a.b=c"});
    CHECK(command.options.until == 2.5);
    CHECK(command.options.out == "results");
    CHECK(command.options.threads == 3);
    CHECK(command.options.quiet);
    CHECK(parse_command_line({"run", "x.toml", "--help"}).help);
    CHECK(parse_command_line({"--help"}).kind == CommandKind::help);
    CHECK(parse_command_line({"keys"}).kind == CommandKind::keys);
}

TEST_CASE("bad flags name the flag and what it allows", "[cli][errors]") {
    CHECK_THAT(parse_error({"run", "s.toml", "--speed", "2"}),
               Contains("--speed") && Contains("allowed"));
    CHECK_THAT(parse_error({"run", "s.toml", "--until"}), Contains("--until: missing value"));
    CHECK_THAT(parse_error({"run", "s.toml", "--until", "soon"}),
               Contains("--until") && Contains("not a number"));
    CHECK_THAT(parse_error({"run", "s.toml", "--until", "0"}),
               Contains("--until") && Contains("> 0"));
    CHECK_THAT(parse_error({"run", "s.toml", "--until", "-1"}),
               Contains("--until") && Contains("> 0"));
    CHECK_THAT(parse_error({"run", "s.toml", "--threads", "0"}),
               Contains("--threads") && Contains(">= 1"));
    CHECK_THAT(parse_error({"run", "s.toml", "--threads", "two"}),
               Contains("--threads") && Contains("integer"));
    CHECK_THAT(parse_error({"run", "s.toml", "--set"}), Contains("--set: missing value"));
    CHECK_THAT(parse_error({"run"}), Contains("missing SCENE"));
    CHECK_THAT(parse_error({"run", "a.toml", "b.toml"}), Contains("b.toml"));
    CHECK_THAT(parse_error({"fly"}),
               Contains("fly") && Contains("allowed: run, render, record, snapshot, serve, keys"));
    CHECK_THAT(parse_error({"serve", "s.toml", "--port", "-1"}),
               Contains("--port") && Contains("0..65535"));
    CHECK_THAT(parse_error({"serve", "s.toml", "--quality", "99"}),
               Contains("--quality") && Contains("50..95"));
    CHECK_THAT(parse_error({"serve", "s.toml", "--fps-cap", "0"}),
               Contains("--fps-cap") && Contains("1..120"));
    CHECK_THAT(parse_error({"serve", "s.toml", "--bind", ""}), Contains("--bind"));
    CHECK_THAT(parse_error({"serve", "s.toml", "--frames", "f"}),
               Contains("serve: unknown option --frames") && Contains("--test-hooks"));
    CHECK_THAT(parse_error({}), Contains("missing command"));
}

TEST_CASE("help explains commands, options, exit codes and outputs", "[cli]") {
    const CommandResult help = run_hmps({"--help"});
    CHECK(help.exit_code == 0);
    CHECK_THAT(help.out,
               Contains("hmps run SCENE") && Contains("hmps keys") && Contains("Exit codes"));
    const CommandResult run_help = run_hmps({"run", "--help"});
    CHECK(run_help.exit_code == 0);
    for (const char* text : {"--set", "--until", "--out", "--threads", "--quiet", "timeseries.csv",
                             "summary.json", "3 numerical failure"})
        CHECK_THAT(run_help.out, Contains(text));
}

TEST_CASE("`hmps keys` prints the registry, as embedded in scenes/README.md", "[cli][docs]") {
    const CommandResult keys = run_hmps({"keys"});
    CHECK(keys.exit_code == 0);
    CHECK(keys.out == keys_markdown());
    CHECK_THAT(source_file("scenes/README.md"),
               Contains("<!-- keys:begin -->\n" + keys.out + "<!-- keys:end -->"));
}

TEST_CASE("usage errors exit 2 with one line on stderr", "[cli][errors]") {
    check_one_line_error(run_hmps({}));
    const CommandResult unknown = run_hmps({"run", cantilever_path, "--frobnicate"});
    check_one_line_error(unknown);
    CHECK_THAT(unknown.err, Contains("--frobnicate"));
    check_one_line_error(run_hmps({"run", cantilever_path, "--threads", "0"}));
}

TEST_CASE("a missing or bad scene exits 2 with one located line", "[cli][errors]") {
    ScratchDirectory directory;
    const CommandResult missing = run_hmps({"run", directory.file("nowhere.toml")});
    check_one_line_error(missing);
    CHECK_THAT(missing.err, Contains("nowhere.toml") && Contains("no such file"));

    const std::string text =
        replaced(source_file("scenes/cantilever.toml"), "poisson = 0.4", "poisson = 0.7");
    write_text(directory.file("bad.toml"), text);
    const CommandResult bad =
        run_hmps({"run", directory.file("bad.toml"), "--out", directory.file("out")});
    check_one_line_error(bad);
    CHECK_THAT(bad.err, Contains(directory.file("bad.toml") + ":" + position_of(text, "0.7") +
                                 ": material.poisson"));
    CHECK_FALSE(std::filesystem::exists(directory.file("out") + "/summary.json"));

    const CommandResult bad_override = run_hmps(
        {"run", cantilever_path, "--set", "shell.spacng=1", "--out", directory.file("out")});
    check_one_line_error(bad_override);
    CHECK_THAT(bad_override.err, Contains("--set shell.spacng"));
}

TEST_CASE("a short run exits 0 and writes a complete summary and timeseries", "[cli][run]") {
    ScratchDirectory directory;
    const std::string out = directory.file("result");
    const CommandResult result = run_hmps({"run", cantilever_path, "--set", "shell.spacing=1",
                                           "--until", "1", "--out", out, "--threads", "1"});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    CHECK(result.err.empty()); // no progress bar when stderr is not a terminal
    CHECK_THAT(result.out, Contains("masters 121") && Contains("probe tip"));

    const Json summary = parse_json(read_text(out + "/summary.json"));
    CHECK(summary["scene"].string == "cantilever");
    CHECK(summary["status"].string == "ok");
    CHECK(summary["message"].string.empty());
    CHECK(summary["masters"].number == 121); // 11 x 11 at spacing 1
    CHECK(summary["slaves"].number > 0);
    CHECK(summary["spacing"].number == Approx(1.0));
    CHECK(summary["spacing_requested"].number == 1.0);
    REQUIRE(summary["cells"].array.size() == 2);
    CHECK(summary["cells"].array[0].number == 10);
    CHECK(summary["threads"].number == 1);
    CHECK(summary["duration"].number == 1.0);
    CHECK(summary["rotations"].string == "small");
    CHECK(summary["rotary_inertia_scaling"].kind == Json::Kind::boolean);
    const double dt = summary["dt"].number;
    CHECK(dt == Approx(0.9 * summary["dt_stable"].number));
    CHECK(summary["safety"].number == 0.9);
    // Fixed dt, first step count reaching t = 1: never short of it, never a whole step over.
    CHECK(summary["steps"].number == std::ceil(1.0 / dt - 1e-9));
    CHECK(summary["time_reached"].number >= 1.0 - 1e-12);
    CHECK(summary["time_reached"].number < 1.0 + dt);
    CHECK(summary["wall_s"].number >= 0.0);
    CHECK(summary["master_steps_per_s"].number > 0.0);
    CHECK(summary["energy_initial"].number > 0.0);
    CHECK(summary["energy_rel_error_max"].number < 0.05);
    const Json& tip = summary["probes"]["tip"];
    CHECK(tip["reference"].array[0].number == 10.0);
    CHECK(tip["reference"].array[1].number == 5.0);
    CHECK(tip["displacement"].array[2].number > 0.0);  // rising during the first quarter period
    CHECK(tip["first_peak"].kind == Json::Kind::null); // the first peak comes at ~2.4 s
    CHECK(tip["half_period_s"].kind == Json::Kind::null);
    CHECK(tip["zero_crossings"].number == 0);

    const std::string csv = read_text(out + "/timeseries.csv");
    const std::vector<std::string> header = csv_header(csv);
    for (const char* column :
         {"time", "kinetic_translational", "kinetic_rotational", "membrane", "shear", "bending",
          "total", "energy_rel_error", "linear_x", "linear_y", "linear_z", "angular_x", "angular_y",
          "angular_z", "max_rotation", "tip_ux", "tip_uy", "tip_uz"})
        CHECK(std::find(header.begin(), header.end(), column) != header.end());
    // t = 0 plus one row per output interval (1 s / 500, coarser than dt: one row per step).
    const long rows = std::count(csv.begin(), csv.end(), '\n') - 1;
    CHECK(rows == static_cast<long>(summary["steps"].number) + 1);
    CHECK(temporaries_in(out) == 0);
}

TEST_CASE("a quiet run prints nothing and the default output directory is out/<name>",
          "[cli][run]") {
    ScratchDirectory directory;
    const std::string scene = replaced(source_file("scenes/cantilever.toml"),
                                       "name = \"cantilever\"", "name = \"quiet_case\"");
    write_text(directory.file("scene.toml"), scene);
    const std::string command =
        "cd " + shell_quoted(directory.path().string()) + " && " + shell_quoted(HMPS_EXECUTABLE) +
        " run scene.toml --set shell.spacing=1 --until 0.2 --quiet >stdout.txt 2>&1";
    CHECK(std::system(command.c_str()) == 0);
    CHECK(read_text(directory.file("stdout.txt")).empty());
    CHECK(std::filesystem::exists(directory.file("out/quiet_case/summary.json")));
}

TEST_CASE("a numerical failure exits 3 and still writes the outputs up to it", "[cli][run]") {
    ScratchDirectory directory;
    const std::string out = directory.file("failed");
    const CommandResult result =
        run_hmps({"run", cantilever_path, "--set", "shell.spacing=1", "--set",
                  "model.theta_max=0.01", "--set", "initial.amplitude=1", "--out", out, "--quiet"});
    CHECK(result.exit_code == 3);
    CHECK_THAT(result.err, StartsWith("hmps: numerical failure: step "));
    CHECK_THAT(result.err, Contains("model.theta_max") && Contains("model.rotations = \"finite\""));
    CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
    const Json summary = parse_json(read_text(out + "/summary.json"));
    CHECK(summary["status"].string == "failed");
    CHECK_THAT(summary["message"].string, Contains("master"));
    const std::string csv = read_text(out + "/timeseries.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') >= 3); // header, t = 0, the failing state
}

TEST_CASE("an output directory that cannot be created exits 2 before running", "[cli][errors]") {
    ScratchDirectory directory;
    write_text(directory.file("file"), "not a directory");
    const CommandResult result = run_hmps(
        {"run", cantilever_path, "--set", "shell.spacing=1", "--out", directory.file("file")});
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("--out"));
}

TEST_CASE("a full disk exits 2 naming the file and the reason, the earlier results intact",
          "[cli][run][errors]") {
    ScratchDirectory directory;
    const std::string out = directory.file("result");
    const ScratchMount disk(out, "size=64k");
    if (!disk.mounted()) return;
    const std::vector<std::string> first = {"run",     cantilever_path, "--set", "shell.spacing=1",
                                            "--until", "0.05",          "--out", out,
                                            "--quiet"};
    REQUIRE(run_hmps(first).exit_code == 0);
    const std::string earlier_summary = read_text(out + "/summary.json");
    const std::string earlier_csv = read_text(out + "/timeseries.csv");
    fill_disk(out);
    const CommandResult second = run_hmps({"run", cantilever_path, "--set", "shell.spacing=1",
                                           "--until", "1", "--out", out, "--quiet"});
    check_one_line_error(second);
    CHECK_THAT(second.err, Contains(out + "/timeseries.csv") && Contains(std::strerror(ENOSPC)) &&
                               Contains("untouched"));
    CHECK(read_text(out + "/summary.json") == earlier_summary);
    CHECK(read_text(out + "/timeseries.csv") == earlier_csv);
    CHECK(temporaries_in(out) == 0);
}

TEST_CASE("frames, VTK files and a movie on a full disk exit 2 with the OS's reason",
          "[cli][errors][render]") {
    ScratchDirectory directory;
    const std::string disk_path = directory.file("disk");
    const ScratchMount disk(disk_path, "size=64k");
    if (!disk.mounted()) return;
    std::filesystem::create_directories(disk_path + "/frames");
    std::filesystem::create_directories(disk_path + "/vtk");
    fill_disk(disk_path);
    const std::string out = directory.file("out");
    for (const auto& [flag, command, target] :
         {std::tuple{"--frames", "render", disk_path + "/frames"},
          std::tuple{"--vtk", "run", disk_path + "/vtk"},
          std::tuple{"-o", "record", disk_path + "/m.mp4"}}) {
        DYNAMIC_SECTION(flag) {
            const std::vector<std::string> extra = {flag, target, "--out", out};
            const CommandResult result = run_hmps(cantilever_command(command, extra));
            check_one_line_error(result);
            CHECK_THAT(result.err, Contains(target) && Contains(std::strerror(ENOSPC)));
            CHECK(temporaries_in(disk_path) == 0);
            if (std::string(command) == "record") CHECK_FALSE(std::filesystem::exists(target));
        }
    }
}

TEST_CASE("an unwritable or impossible output place exits 2 at once with the OS's reason",
          "[cli][errors]") {
    ScratchDirectory directory;
    write_text(directory.file("file"), "a regular file");
    const std::string below_file = directory.file("file") + "/below";
    const std::string read_only = directory.file("read_only");
    ScratchMount mount(read_only, "size=64k");
    const bool have_read_only = mount.mounted() && mount.make_read_only();
    // named: the path the message names, the folder of an -o FILE that cannot be made.
    struct Case {
        std::string command, flag, target, named, reason, what;
    };
    std::vector<Case> cases;
    for (const auto& [command, flag, name] :
         {std::tuple{"run", "--out", "out"}, std::tuple{"render", "--frames", "frames"},
          std::tuple{"run", "--vtk", "vtk"}, std::tuple{"record", "-o", "m.mp4"},
          std::tuple{"snapshot", "-o", "s.png"}}) {
        const bool file = std::string(flag) == "-o";
        const auto place = [&](const std::string& folder, const std::string& reason,
                               const std::string& what) {
            return Case{command, flag, folder + "/" + name, file ? folder : folder + "/" + name,
                        reason,  what};
        };
        cases.push_back(place(below_file, std::strerror(ENOTDIR), "under a regular file"));
        cases.push_back(place("/proc/hmps_test", "", "in /proc"));
        if (have_read_only)
            cases.push_back(place(read_only, std::strerror(EROFS), "on a read-only mount"));
    }
    // An existing file where a directory must go, and an existing directory where a file must.
    for (const auto& [command, flag] :
         {std::pair{"run", "--out"}, std::pair{"render", "--frames"}, std::pair{"run", "--vtk"}})
        cases.push_back({command, flag, directory.file("file"), directory.file("file"),
                         std::strerror(ENOTDIR), "an existing file"});
    for (const auto& [command, name] :
         {std::pair{"record", "m.mp4"}, std::pair{"snapshot", "s.png"}}) {
        std::filesystem::create_directories(directory.file(name));
        cases.push_back({command, "-o", directory.file(name), directory.file(name),
                         std::strerror(EISDIR), "an existing directory"});
    }
    for (const Case& c : cases) {
        DYNAMIC_SECTION(c.command << " " << c.flag << " " << c.what) {
            std::vector<std::string> extra = {c.flag, c.target};
            if (c.flag != "--out" && c.command != "snapshot")
                extra.insert(extra.end(), {"--out", directory.file("o")});
            if (c.command == "snapshot") extra.insert(extra.end(), {"--time", "0.2"});
            const CommandResult result = run_hmps(cantilever_command(c.command, extra));
            check_one_line_error(result);
            CHECK_THAT(result.err, Contains(c.flag + " " + c.named) && Contains(c.reason));
            // At once: before the run, so no results either.
            CHECK_FALSE(std::filesystem::exists(directory.file("o") + "/summary.json"));
        }
    }
    CHECK(read_text(directory.file("file")) == "a regular file");
}

TEST_CASE("an output directory another hmps is writing is refused naming the process",
          "[cli][errors]") {
    ScratchDirectory directory;
    const std::string out = directory.file("out");
    prepare_output_directory(out); // this test process holds the lock, as a running hmps would
    const CommandResult refused = run_hmps(cantilever_command("run", {"--out", out}));
    check_one_line_error(refused);
    CHECK_THAT(refused.err, Contains("--out " + out) && Contains("is being written by process " +
                                                                 std::to_string(::getpid())));
    CHECK_FALSE(std::filesystem::exists(out + "/summary.json"));
    release_output_locks();
    CHECK(run_hmps(cantilever_command("run", {"--out", out})).exit_code == 0);
}

TEST_CASE("refused at once: a snapshot past the scene's end, zero fps, size or threads",
          "[cli][errors]") {
    ScratchDirectory directory;
    const std::string image = directory.file("s.png");
    const CommandResult late =
        run_hmps(cantilever_command("snapshot", {"--time", "1e6", "-o", image}));
    check_one_line_error(late);
    CHECK_THAT(late.err,
               Contains("--time") && Contains("scene.duration") && Contains("allowed: 0.."));
    CHECK_FALSE(std::filesystem::exists(image));
    for (const auto& [flag, value, allowed] :
         {std::tuple{"--fps", "0", "0 < x"}, std::tuple{"--size", "0x0", "16 <= x <= 8192"},
          std::tuple{"--size", "8193x720", "16 <= x <= 8192"},
          std::tuple{"--threads", "0", ">= 1"}}) {
        const CommandResult result =
            run_hmps(cantilever_command("record", {flag, value, "-o", directory.file("m.mp4")}));
        check_one_line_error(result);
        CHECK_THAT(result.err, Contains(flag) && Contains(allowed));
    }
}

namespace {

const std::string gravity_plate = R"(
[scene]
name = "gravity_plate"
duration = 0.05
[shell]
size = [2.0, 1.0]
spacing = 0.2
thickness = 0.1
[material]
young = 1.0e9
poisson = 0.3
density = 1000.0
[[constraint]]
type = "clamp"
edge = "x-"
[[load]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
[[probe]]
name = "tip"
at = [2.0, 0.5]
)";

} // namespace

TEST_CASE("hmps run solves a static scene and reports it", "[cli][run][static]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    const std::string out = directory.file("out");
    const CommandResult result = run_hmps(
        {"run", directory.file("beam.toml"), "--out", out, "--set", "load[0].ramp.duration=0.05"});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.out, Contains("static solve (newton) converged") &&
                               Contains("rotary inertia not scaled (auto: h >= spacing)") &&
                               Contains("probe tip") && Contains("displacement"));
    const Json summary = parse_json(read_text(out + "/summary.json"));
    const Json& solve = summary["static"];
    CHECK(solve["converged"].boolean);
    CHECK(solve["method"].string == "newton");
    CHECK(solve["iterations"].number > 0);
    CHECK(solve["load_cuts"].number == 0);
    CHECK(solve["residual"].number <= solve["tolerance"].number);
    CHECK(solve["tolerance"].number == 1e-6);
    CHECK(summary["time_reached"].number >= 0.05); // the ramp ran to its end
    CHECK(summary["rotary_inertia_reason"].string == "auto: h >= spacing");
    CHECK(summary["geometry"].string == "rectangle");
    // Timoshenko: P L^3/(3 E I) + P L/(k G A) with P = 25 N/m x 0.4 m.
    const double expected = 10.0 * 8.0 / (3.0 * 1e7 * 0.4 * 0.064 / 12.0) +
                            10.0 * 2.0 / (5.0 / 6.0 * 0.5e7 * 0.4 * 0.4);
    const Json& u = summary["probes"]["tip"]["displacement"];
    CHECK(-u.array[2].number == Approx(expected).epsilon(0.03));

    // The relaxation reaches the same equilibrium, to its tolerance.
    const CommandResult relaxed =
        run_hmps({"run", directory.file("beam.toml"), "--out", directory.file("relaxed"), "--set",
                  "static.method=\"relaxation\"", "--quiet"});
    REQUIRE(relaxed.exit_code == 0);
    const Json by_relaxation = parse_json(read_text(directory.file("relaxed") + "/summary.json"));
    CHECK(by_relaxation["static"]["method"].string == "relaxation");
    CHECK(by_relaxation["static"]["resets"].number > 0);
    CHECK(by_relaxation["probes"]["tip"]["displacement"].array[2].number ==
          Approx(u.array[2].number).epsilon(1e-4));
}

TEST_CASE("a static solve that does not converge exits 3 naming the keys to change",
          "[cli][run][static]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    for (const char* method : {"newton", "relaxation"}) {
        const bool newton = std::string(method) == "newton";
        const std::string out = directory.file(std::string("out_") + method);
        const CommandResult result =
            run_hmps({"run", directory.file("beam.toml"), "--out", out, "--set",
                      std::string("static.method=\"") + method + "\"", "--set",
                      newton ? "static.max_iterations=1" : "static.max_iterations=10", "--quiet"});
        CHECK(result.exit_code == 3);
        CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
        CHECK_THAT(result.err, Contains(newton ? "did not converge in 1 Newton iterations"
                                               : "did not converge in 10 relaxation steps") &&
                                   Contains("static.max_iterations") &&
                                   Contains("static.tolerance"));
        const Json summary = parse_json(read_text(out + "/summary.json"));
        CHECK_FALSE(summary["static"]["converged"].boolean);
        CHECK(summary["status"].string == "failed");
    }
}

TEST_CASE("a static solve the supports cannot hold exits 3 naming the free rigid motions",
          "[cli][run][static]") {
    // The beam without its clamp: the tip load meets no support; the linear solve and Newton
    // both find K singular along all six rigid motions.
    std::string free_beam = static_beam_scene;
    const std::string clamp = "[[constraint]]\ntype = \"clamp\"\nedge = \"x-\"\n";
    REQUIRE(free_beam.find(clamp) != std::string::npos);
    free_beam.erase(free_beam.find(clamp), clamp.size());
    ScratchDirectory directory;
    write_text(directory.file("free.toml"), free_beam);
    for (const char* linear : {"true", "false"}) {
        const CommandResult result =
            run_hmps({"run", directory.file("free.toml"), "--out", directory.file(linear), "--set",
                      std::string("static.linear=") + linear, "--quiet"});
        CHECK(result.exit_code == 3);
        CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
        CHECK_THAT(result.err, Contains("the supports leave 6 rigid motions free") &&
                                   Contains("add a constraint"));
    }
}

TEST_CASE("a static scene takes no end time and cannot be rendered", "[cli][static][errors]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    const CommandResult until = run_hmps(
        {"run", directory.file("beam.toml"), "--until", "1", "--out", directory.file("o")});
    check_one_line_error(until);
    CHECK_THAT(until.err, Contains("--until") && Contains("static"));
    const CommandResult render = run_hmps({"render", directory.file("beam.toml"), "--frames",
                                           directory.file("frames"), "--out", directory.file("o")});
    check_one_line_error(render);
    CHECK_THAT(render.err, Contains("scene.static"));
}

TEST_CASE("a sudden load from rest runs clean; an unstable step exits 3", "[cli][run][energy]") {
    ScratchDirectory directory;
    write_text(directory.file("plate.toml"), gravity_plate);
    const CommandResult ok =
        run_hmps({"run", directory.file("plate.toml"), "--out", directory.file("ok"), "--quiet"});
    INFO(ok.err);
    CHECK(ok.exit_code == 0);
    const Json summary = parse_json(read_text(directory.file("ok") + "/summary.json"));
    CHECK(summary["energy_initial"].number == 0.0);
    CHECK(summary["external_work"].number > 0.0);
    CHECK(summary["energy_rel_error_max"].number < 0.01);
    CHECK(summary["probes"]["tip"]["displacement"].array[2].number < 0.0); // sagging

    const CommandResult unstable =
        run_hmps({"run", directory.file("plate.toml"), "--out", directory.file("bad"), "--set",
                  "time.safety=1.5", "--quiet"});
    CHECK(unstable.exit_code == 3);
    CHECK_THAT(unstable.err, Contains("numerical failure") && Contains("time.safety (now 1.5)"));
}

TEST_CASE("summary states the geometry and why rotary inertia is scaled", "[cli][run]") {
    ScratchDirectory directory;
    write_text(directory.file("cylinder.toml"),
               "[scene]\nduration = 0.001\n[shell]\ngeometry = \"cylinder\"\nradius = 1.0\n"
               "length = 1.0\nspacing = 0.5\nthickness = 0.01\n[material]\nyoung = 1e6\n"
               "poisson = 0.3\ndensity = 1000.0\n[[probe]]\nname = \"top\"\nat = [0.5, 0, 1]\n");
    const CommandResult result = run_hmps({"run", directory.file("cylinder.toml"), "--out",
                                           directory.file("out"), "--vtk", directory.file("vtk")});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.out,
               Contains("cylinder") && Contains("rotary inertia scaled (auto: h < spacing)"));
    const Json summary = parse_json(read_text(directory.file("out") + "/summary.json"));
    CHECK(summary["geometry"].string == "cylinder");
    CHECK(summary["cells"].kind == Json::Kind::null);
    CHECK(summary["rotary_inertia_scaling"].boolean);
    CHECK(summary["rotary_inertia_reason"].string == "auto: h < spacing");
    CHECK(std::abs(summary["probes"]["top"]["displacement"].array[2].number) < 1e-12);
    CHECK(std::filesystem::exists(directory.file("vtk") + "/cylinder.pvd"));
}

namespace {

// The shipped cantilever with its [initial] table replaced, at dx = 1 m (11 x 11 masters).
std::string cantilever_starting(const std::string& initial) {
    const std::string scene = read_text(cantilever_path);
    const std::size_t begin = scene.find("[initial]"), end = scene.find("[[probe]]");
    REQUIRE(begin != std::string::npos);
    REQUIRE(end > begin);
    return scene.substr(0, begin) + initial + "\n" + scene.substr(end);
}

// Every degree of freedom perturbed: energy in the highest modes from the first step.
const std::string random_start = "[initial]\ntype = \"random\"\nseed = 7\ndisplacement = 1e-4\n"
                                 "velocity = 1e-3\nrotation = 1e-4\nangular_velocity = 1e-3\n";

struct StressRun {
    CommandResult result;
    Json summary;
};

StressRun stress_run(ScratchDirectory& directory, const std::string& name,
                     const std::string& initial, std::vector<std::string> sets) {
    write_text(directory.file(name + ".toml"), cantilever_starting(initial));
    std::vector<std::string> arguments = {"run",
                                          directory.file(name + ".toml"),
                                          "--out",
                                          directory.file(name),
                                          "--quiet",
                                          "--threads",
                                          "1",
                                          "--set",
                                          "shell.spacing=1"};
    for (const std::string& set : sets)
        arguments.insert(arguments.end(), {"--set", set});
    StressRun run{run_hmps(arguments), {}};
    run.summary = parse_json(read_text(directory.file(name) + "/summary.json"));
    return run;
}

} // namespace

// Fast cells of bench/stability. A rough start meets the leapfrog's own energy error in its
// top modes, up to phi^2 / (4 - phi^2) of their energy at omega dt = phi: bounded but above
// the default 5 % alarm, so those runs allow 100 % (checks.energy_growth = 1).
TEST_CASE("a random start runs bounded at 0.9 of the stable step and stops above it",
          "[cli][stability]") {
    ScratchDirectory directory;
    const StressRun stable = stress_run(directory, "stable", random_start,
                                        {"checks.energy_growth=1", "scene.duration=60"});
    INFO(stable.result.err);
    CHECK(stable.result.exit_code == 0);
    CHECK(stable.summary["steps"].number == std::ceil(60.0 / stable.summary["dt"].number - 1e-9));
    CHECK(stable.summary["energy_rel_error_max"].number < 0.25); // measured 0.16

    const StressRun above =
        stress_run(directory, "above", random_start,
                   {"checks.energy_growth=1", "scene.duration=60", "time.safety=1.2"});
    CHECK(above.result.exit_code == 3);
    CHECK_THAT(above.result.err,
               Contains("numerical failure") && Contains("time.safety (now 1.2)"));
    CHECK(above.summary["steps"].number < 20); // an unstable step shows within a few steps

    // The small model's directors run past their bound too, but the step is the cause.
    const StressRun small =
        stress_run(directory, "small", random_start,
                   {"checks.energy_growth=1", "scene.duration=60", "time.safety=1.2",
                    "model.rotations=small", "output.interval=10"});
    CHECK(small.result.exit_code == 3);
    CHECK_THAT(small.result.err, Contains("time.safety (now 1.2)"));
    CHECK_THAT(small.result.err, !Contains("smaller load"));
}

TEST_CASE("a tip deflection of the order of the length stops `small` at its bound; `finite` runs",
          "[cli][stability]") {
    ScratchDirectory directory;
    // V0 = omega L with omega = pi / 4.8 s: a first tip peak of about L = 10 m.
    const std::string large = "[initial]\ntype = \"cantilever_mode\"\namplitude = 6.5\n";
    const StressRun small = stress_run(directory, "small", large, {"model.rotations=small"});
    CHECK(small.result.exit_code == 3);
    CHECK_THAT(small.result.err,
               Contains("model.theta_max = 0.3") && Contains("model.rotations = \"finite\""));
    const StressRun finite = stress_run(directory, "finite", large, {"model.rotations=finite"});
    INFO(finite.result.err);
    CHECK(finite.result.exit_code == 0);
    CHECK(finite.summary["probes"]["tip"]["first_peak"]["value"].number > 5.0); // measured 7.7 m
    CHECK(finite.summary["energy_rel_error_max"].number < 0.01);                // measured 0.0033
}

TEST_CASE("a checkerboard start and a 1e-4 thin plate with rotary scaling stay bounded",
          "[cli][stability]") {
    ScratchDirectory directory;
    // The checkerboard is the top of the spectrum (the bond shear and the bond-row weights see
    // it whole), so at the default safety (omega dt = 1.8) it meets the leapfrog's nonlinear
    // resonance at omega dt = sqrt 3, and the run stops naming the safety that runs: 0.86,
    // where it is bounded (measured 0.87; the synchronous energy of a top mode swings by up
    // to phi^2 / (4 - phi^2)).
    const std::string checkerboard =
        "[initial]\ntype = \"checkerboard\"\nvelocity = [0.01, 0.01, 0.01]\n";
    const StressRun resonant = stress_run(directory, "resonant", checkerboard,
                                          {"checks.energy_growth=1", "scene.duration=60"});
    CHECK(resonant.result.exit_code == 3);
    CHECK_THAT(resonant.result.err, Contains("time.safety (now 0.9") && Contains("at most 0.86"));
    const StressRun checker =
        stress_run(directory, "checker", checkerboard,
                   {"checks.energy_growth=1", "scene.duration=60", "time.safety=0.86"});
    INFO(checker.result.err);
    CHECK(checker.result.exit_code == 0);
    CHECK(checker.summary["energy_rel_error_max"].number < 1.0);

    const StressRun thin =
        stress_run(directory, "thin", random_start,
                   {"checks.energy_growth=1", "scene.duration=60", "shell.thickness=0.001",
                    "model.rotary_inertia_scaling=true"});
    INFO(thin.result.err);
    CHECK(thin.result.exit_code == 0);
    CHECK(thin.summary["rotary_inertia_scaling"].boolean);
    CHECK(thin.summary["steps"].number == std::ceil(60.0 / thin.summary["dt"].number - 1e-9));
    CHECK(thin.summary["energy_rel_error_max"].number < 0.4); // measured 0.27
}

TEST_CASE("a checkerboard on a triangle mesh is an input error", "[cli][stability][errors]") {
    ScratchDirectory directory;
    write_text(directory.file("square.obj"),
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
    write_text(directory.file("mesh.toml"),
               "[shell]\ngeometry = \"mesh\"\nfile = \"square.obj\"\nthickness = 0.1\n"
               "[material]\nyoung = 1e6\npoisson = 0.3\ndensity = 1000.0\n"
               "[initial]\ntype = \"checkerboard\"\nvelocity = [0.0, 0.0, 1.0]\n");
    const CommandResult result = run_hmps({"run", directory.file("mesh.toml"), "--until", "0.1",
                                           "--out", directory.file("out"), "--quiet"});
    check_one_line_error(result);
    CHECK_THAT(result.err,
               Contains("initial.type = \"checkerboard\"") && Contains("quadrilateral lattice"));
}

TEST_CASE("hmps run on a [solid] plate gives the solid engine's half period", "[cli][run][solid]") {
    // The seed's plate as a block with 3 layers (spacing 1 m): bench/shell_vs_solid measures
    // its tip half period as 4.52876 s (bench/results/shell_vs_solid.txt, the mean over the
    // thickness); the probe follows the mid-layer master, within 0.1 % of it.
    ScratchDirectory directory;
    const std::string scene = std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml";
    const std::string one = directory.file("one"), two = directory.file("two");
    const CommandResult result =
        run_hmps({"run", scene, "--set", "solid.spacing=1.0", "--out", one, "--threads", "1"});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.out, Contains("block (3-D solid), masters 363") && Contains("probe tip"));
    const Json summary = parse_json(read_text(one + "/summary.json"));
    CHECK(summary["status"].string == "ok");
    CHECK(summary["geometry"].string == "block");
    CHECK(summary["masters"].number == 11 * 11 * 3);
    REQUIRE(summary["cells"].array.size() == 3);
    CHECK(summary["cells"].array[2].number == 2);
    CHECK(summary["rotations"].string == "none");
    CHECK(summary["dt"].number == Approx(0.9 * summary["dt_stable"].number));
    CHECK(summary["steps"].number == std::ceil(20.0 / summary["dt"].number - 1e-9));
    CHECK(summary["energy_rel_error_max"].number < 3e-3);
    const Json& tip = summary["probes"]["tip"];
    CHECK(tip["reference"].array[2].number == 1.0);
    CHECK(tip["zero_crossings"].number == 4);
    CHECK(tip["half_period_s"].number == Approx(4.52876).epsilon(1e-3));
    // A thick plate is stiffer in shear than the shell at this resolution: the shell's
    // converged 4.822 s is 6 % away, the solid's own converged 4.775 s 5 %.
    CHECK(tip["first_peak"]["value"].number == Approx(0.0142).epsilon(0.02));
    const std::vector<std::string> header = csv_header(read_text(one + "/timeseries.csv"));
    for (const char* column : {"time", "kinetic", "strain", "total", "energy_rel_error", "linear_z",
                               "angular_y", "tip_uz"})
        CHECK(std::find(header.begin(), header.end(), column) != header.end());

    const CommandResult parallel = run_hmps(
        {"run", scene, "--set", "solid.spacing=1.0", "--out", two, "--threads", "2", "--quiet"});
    REQUIRE(parallel.exit_code == 0);
    CHECK(read_text(one + "/timeseries.csv") == read_text(two + "/timeseries.csv"));
}

TEST_CASE("a [solid] scene that steps unstably exits 3", "[cli][solid][errors]") {
    ScratchDirectory directory;
    const std::string scene = std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml";
    const CommandResult unstable = run_hmps({"run", scene, "--set", "solid.spacing=1.0", "--set",
                                             "time.safety=1.5", "--out", directory.file("out")});
    CHECK(unstable.exit_code == 3);
    CHECK_THAT(unstable.err, Contains("numerical failure: step ") && Contains("time.safety"));
    CHECK(parse_json(read_text(directory.file("out") + "/summary.json"))["status"].string ==
          "failed");
}

namespace {

const std::string thick_block = std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml";

// The block at 3 layers (363 masters), 0.5 s, small frames: fast to step and to draw.
std::vector<std::string> small_block(std::vector<std::string> command) {
    for (const char* setting : {"solid.spacing=1.0", "scene.duration=0.5", "render.width=96",
                                "render.height=64", "render.samples=1"})
        command.insert(command.end(), {"--set", setting});
    return command;
}

render::Image read_png(const std::string& path) {
    const std::string bytes = read_text(path);
    return render::decode_png(std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
}

std::size_t files_ending(const std::string& directory, const std::string& extension) {
    std::size_t count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        count += entry.path().extension() == extension;
    return count;
}

} // namespace

TEST_CASE("hmps snapshot, render and record draw a [solid] block", "[cli][solid][render]") {
    ScratchDirectory directory;
    SECTION("snapshot") {
        const std::string image = directory.file("block.png");
        const CommandResult result =
            run_hmps(small_block({"snapshot", thick_block, "--time", "0.3", "-o", image}));
        INFO(result.err);
        REQUIRE(result.exit_code == 0);
        CHECK_THAT(result.out, Contains("thick_block: t = 0.3") && Contains(image));
        const render::Image decoded = read_png(image);
        CHECK(decoded.width == 96);
        CHECK(decoded.height == 64);
        // The block covers the middle of the frame: the centre pixel is not the white
        // background.
        const std::uint8_t* centre = &decoded.rgb[3 * (32 * 96 + 48)];
        CHECK(centre[0] + centre[1] + centre[2] < 3 * 250);
    }
    SECTION("render") {
        const CommandResult result =
            run_hmps(small_block({"render", thick_block, "--frames", directory.file("frames"),
                                  "--fps", "10", "--out", directory.file("out")}));
        INFO(result.err);
        REQUIRE(result.exit_code == 0);
        CHECK(files_ending(directory.file("frames"), ".png") == 6); // t = 0, 0.1, ..., 0.5
        CHECK(parse_json(read_text(directory.file("out/summary.json")))["geometry"].string ==
              "block");
    }
    SECTION("record") {
        const std::string movie = directory.file("block.mp4");
        const CommandResult result = run_hmps(small_block(
            {"record", thick_block, "-o", movie, "--fps", "10", "--out", directory.file("out")}));
        INFO(result.err);
        REQUIRE(result.exit_code == 0);
        CHECK_THAT(result.out, Contains("6 frames in " + movie));
        CHECK(std::filesystem::file_size(movie) > 0);
        CHECK(std::filesystem::exists(directory.file("out/timeseries.csv")));
    }
}

TEST_CASE("hmps run --vtk on a [solid] block writes .vtu files and their .pvd",
          "[cli][solid][vtk]") {
    ScratchDirectory directory;
    const CommandResult result =
        run_hmps(small_block({"run", thick_block, "--vtk", directory.file("vtk"), "--vtk-interval",
                              "0.1", "--out", directory.file("out")}));
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    CHECK(files_ending(directory.file("vtk"), ".vtu") == 6);
    CHECK(files_ending(directory.file("vtk"), ".vtp") == 0);
    const std::string collection = read_text(directory.file("vtk/thick_block.pvd"));
    CHECK_THAT(collection, Contains("file=\"thick_block_000005.vtu\""));
    CHECK_THAT(read_text(directory.file("vtk/thick_block_000005.vtu")),
               Contains("NumberOfPoints=\"363\" NumberOfCells=\"200\""));
    CHECK_THAT(result.out, Contains("6 VTK files"));
}

TEST_CASE("a shell-only colour field on a [solid] block is a one-line error naming render.field",
          "[cli][solid][render][errors]") {
    ScratchDirectory directory;
    const CommandResult result =
        run_hmps(small_block({"snapshot", thick_block, "--time", "0", "-o", directory.file("s.png"),
                              "--set", "render.field=\"von_mises\""}));
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("render.field") && Contains("shell quantity") &&
                               Contains("\"vertical_displacement\""));
    CHECK_FALSE(std::filesystem::exists(directory.file("s.png")));
}
