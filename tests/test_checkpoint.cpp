// Checkpoints (app/checkpoint.hpp, app/archive.hpp, docs/checkpoint.md): the archive format and
// its refusals, a resumed run that gives the uninterrupted run's bits on another thread count
// (shell and solid, in a session and through `hmps run --resume`), drawing from a saved run,
// and the static solution's snapshot and VTK times.
#include "app_test_support.hpp"

#include "app/archive.hpp"
#include "app/checkpoint.hpp"
#include "app/errors.hpp"
#include "app/session.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <regex>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";
const std::string block_path = std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml";
const std::string drape_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cloth_drape.toml";

// Threads for a block of the test, restored after it.
class ThreadCount {
  public:
    explicit ThreadCount(int threads) : saved_(omp_get_max_threads()) {
        omp_set_num_threads(threads);
    }
    ~ThreadCount() { omp_set_num_threads(saved_); }

  private:
    int saved_;
};

void check_one_line_error(const CommandResult& result) {
    INFO(result.err);
    CHECK(result.exit_code == 2);
    CHECK(result.err.starts_with("hmps: error: "));
    CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
}

// Everything a checkpoint holds of a session's run, as its bytes: equal bytes, equal bits.
std::string saved_bytes(const Session& session) {
    ArchiveWriter archive(checkpoint_format_version);
    add_identity(archive, session.identity(0.0));
    session.save(archive);
    return archive.bytes();
}

ArchiveReader reader_of(const Session& session) {
    return ArchiveReader(saved_bytes(session), "memory", checkpoint_format_version);
}

// A session stepped to the end in one go, and one that took a checkpoint at `at`, was
// restored into a fresh session on two threads and stepped on from there: the same bits.
template <class MakeSession> void check_resume_is_exact(MakeSession make_session, double at) {
    std::string whole;
    std::string checkpoint;
    {
        ThreadCount one(1);
        Session session = make_session();
        session.advance_to(at);
        checkpoint = saved_bytes(session);
        session.advance_to(session.end_time());
        whole = saved_bytes(session);
    }
    ThreadCount two(2);
    Session resumed = make_session();
    resumed.restore(ArchiveReader(checkpoint, "checkpoint", checkpoint_format_version));
    CHECK(resumed.time() >= at);
    resumed.advance_to(resumed.end_time());
    CHECK(resumed.steps_taken() < resumed.steps());
    CHECK(saved_bytes(resumed) == whole);
}

} // namespace

TEST_CASE("an archive reads back every entry bit for bit", "[checkpoint]") {
    ArchiveWriter writer(7);
    const std::vector<double> values = {1.0, -0.0, 1e-310, std::numeric_limits<double>::max()};
    const std::vector<int> cells = {-1, 0, 42};
    writer.add("values", values);
    writer.add("cells", cells);
    writer.add("count", 123456789012LL);
    writer.add("note", "two\nlines");
    writer.add("empty", std::vector<double>{});
    const ArchiveReader reader(writer.bytes(), "memory", 7);
    const std::vector<double> read = reader.f64("values");
    REQUIRE(read.size() == values.size());
    CHECK(std::memcmp(read.data(), values.data(), sizeof(double) * values.size()) == 0);
    CHECK(reader.i32("cells") == cells);
    CHECK(reader.integer("count") == 123456789012LL);
    CHECK(reader.text("note") == "two\nlines");
    CHECK(reader.f64("empty").empty());
    // The documented header: magic, version, entry count (docs/checkpoint.md).
    const std::string bytes = writer.bytes();
    CHECK(bytes.substr(0, 8) == "HMPSCKPT");
    CHECK(bytes[8] == 7);
    CHECK(bytes[12] == 5);
}

TEST_CASE("a damaged, truncated, foreign or other-version archive is refused by name",
          "[checkpoint][errors]") {
    ArchiveWriter writer(checkpoint_format_version);
    writer.add("values", std::vector<double>{1.0, 2.0});
    const std::string bytes = writer.bytes();
    const auto refusal = [](std::string data, std::uint32_t version = checkpoint_format_version) {
        try {
            ArchiveReader(std::move(data), "file.ckpt", version);
        } catch (const InputError& error) {
            return std::string(error.what());
        }
        return std::string("accepted");
    };
    CHECK_THAT(refusal(bytes.substr(0, bytes.size() - 3)), Contains("file.ckpt: damaged"));
    std::string flipped = bytes;
    flipped[30] ^= 1;
    CHECK_THAT(refusal(flipped), Contains("damaged or truncated"));
    CHECK_THAT(refusal("not a checkpoint at all"), Contains("not an hmps checkpoint"));
    CHECK_THAT(refusal(bytes, checkpoint_format_version + 1), Contains("format version"));
    const ArchiveReader reader(bytes, "file.ckpt", checkpoint_format_version);
    CHECK_THROWS_WITH(reader.f64("missing"), Contains("no entry missing"));
    CHECK_THROWS_WITH(reader.i32("values"), Contains("values is f64; allowed: i32"));
    CHECK_THROWS_WITH(reader.scalar("values"), Contains("has 2 values; allowed: 1"));
}

TEST_CASE("a restored shell run steps on to the uninterrupted run's bits on another thread "
          "count",
          "[checkpoint][session][threads]") {
    // The cantilever: samples, checks and probes; the cloth: contact, friction, self-contact
    // and strain-rate damping, whose state carries over from one step to the next.
    check_resume_is_exact([] { return Session(cantilever_path, {"shell.spacing=1"}, 1.0); }, 0.37);
    check_resume_is_exact([] { return Session(drape_path, {"shell.spacing=0.1"}, 0.45); }, 0.31);
}

TEST_CASE("a restored solid run steps on to the uninterrupted run's bits", "[checkpoint][solid]") {
    check_resume_is_exact([] { return Session(block_path, {"solid.spacing=1.0"}, 0.5); }, 0.2);
}

TEST_CASE("a checkpoint of another scene or lattice is refused naming what differs",
          "[checkpoint][errors]") {
    Session shell(cantilever_path, {"shell.spacing=1"}, 1.0);
    Session finer(cantilever_path, {"shell.spacing=0.5"}, 1.0);
    Session block(block_path, {"solid.spacing=1.0"}, 0.5);
    CHECK_THROWS_WITH(finer.restore(reader_of(shell)), Contains("memory: state.position has"));
    Session probed(cantilever_path, {"shell.spacing=1", "probe[1].name=mid", "probe[1].at=[5,5]"},
                   1.0);
    CHECK_THROWS_WITH(probed.restore(reader_of(shell)),
                      Contains("timeseries columns (probes) differ"));
    const CheckpointIdentity identity = shell.identity(0.1);
    CHECK_THROWS_WITH(block.restore(reader_of(shell)), Contains("a checkpoint of a shell scene"));
    ArchiveWriter archive(checkpoint_format_version);
    add_identity(archive, identity);
    const CheckpointIdentity read =
        read_identity(ArchiveReader(archive.bytes(), "c", checkpoint_format_version));
    CHECK(read.scene_file == fs::path(cantilever_path).lexically_normal().string());
    CHECK(read.overrides == std::vector<std::string>{"shell.spacing=1"});
    CHECK(read.until == 1.0);
    CHECK(read.interval == 0.1);
    CHECK(read.body == "shell");
    CHECK(read.scene_hash == identity.scene_hash);
    CHECK(scene_hash(cantilever_path, {"shell.spacing=2"}) != identity.scene_hash);
}

TEST_CASE("a session writes checkpoints at every interval and at the end, and draws from them",
          "[checkpoint][session]") {
    ScratchDirectory directory;
    const fs::path checkpoints = directory.path() / "checkpoints";
    Session session(cantilever_path, {"shell.spacing=1"}, 1.0);
    session.write_checkpoints(std::make_unique<CheckpointWriter>(checkpoints), 0.3);
    session.advance_to(session.end_time());
    session.write_checkpoint();
    const std::vector<CheckpointEntry> entries = read_checkpoint_index(checkpoints);
    REQUIRE(entries.size() == 4); // 0.3, 0.6, 0.9 and the end
    const double dt = session.settings().dt;
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(entries[k].time >= 0.3 * static_cast<double>(k + 1) - 1e-12);
        CHECK(entries[k].time < 0.3 * static_cast<double>(k + 1) + dt);
        CHECK(fs::is_regular_file(checkpoints / entries[k].file));
    }
    CHECK(entries.back().step == session.steps());
    CHECK(std::regex_match(entries.back().file, std::regex("[0-9]{9}\\.ckpt")));
    CHECK_FALSE(fs::exists(checkpoints / (entries.back().file + ".tmp")));

    // Drawing at 0.7 s restores the 0.6 s checkpoint and steps only the rest.
    Session drawn(cantilever_path, {"shell.spacing=1"}, 1.0);
    drawn.draw_from(checkpoints, entries);
    drawn.advance_to(0.7);
    Session stepped(cantilever_path, {"shell.spacing=1"}, 1.0);
    stepped.advance_to(0.7);
    CHECK(saved_bytes(drawn) == saved_bytes(stepped));
    CHECK(drawn.steps_taken() == drawn.steps() - entries[1].step);

    // A new run in the same place replaces the index and the checkpoints it listed.
    Session again(cantilever_path, {"shell.spacing=1"}, 1.0);
    again.write_checkpoints(std::make_unique<CheckpointWriter>(checkpoints), 0.5);
    CHECK(read_checkpoint_index(checkpoints).empty());
    CHECK_FALSE(fs::exists(checkpoints / entries[0].file));
}

TEST_CASE("hmps run --resume continues a checkpointed run to the same bits on 2 threads",
          "[checkpoint][cli][threads]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("cantilever.toml");
    write_text(scene, source_file("scenes/cantilever.toml"));
    const std::string whole = directory.file("whole"), cut = directory.file("cut");
    const CommandResult run =
        run_hmps({"run", scene, "--set", "shell.spacing=1", "--until", "1", "--out", whole,
                  "--checkpoint-interval", "0.25", "--threads", "1"});
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK_THAT(run.out, Contains("4 checkpoints in")); // 0.25, 0.5, 0.75 and 1 s, the end

    // The run as if stopped after its second checkpoint: only those two in the index.
    fs::create_directories(cut + "/checkpoints");
    const std::vector<CheckpointEntry> entries =
        read_checkpoint_index(fs::path(whole) / "checkpoints");
    REQUIRE(entries.size() == 4);
    const std::string whole_index = read_text(whole + "/checkpoints/index.txt");
    std::size_t third_line = 0;
    for (int line = 0; line < 3; ++line)
        third_line = whole_index.find('\n', third_line) + 1;
    write_text(cut + "/checkpoints/index.txt", whole_index.substr(0, third_line));
    for (std::size_t k = 0; k < 2; ++k)
        fs::copy_file(fs::path(whole) / "checkpoints" / entries[k].file,
                      fs::path(cut) / "checkpoints" / entries[k].file);
    const CommandResult resumed = run_hmps({"run", "--resume", cut, "--threads", "2", "-q"});
    INFO(resumed.err);
    REQUIRE(resumed.exit_code == 0);
    CHECK(read_text(cut + "/timeseries.csv") == read_text(whole + "/timeseries.csv"));
    const std::vector<CheckpointEntry> after = read_checkpoint_index(fs::path(cut) / "checkpoints");
    REQUIRE(after.size() == 4);
    CHECK(read_text(cut + "/checkpoints/" + after.back().file) ==
          read_text(whole + "/checkpoints/" + entries.back().file));
    const Json summary = parse_json(read_text(cut + "/summary.json"));
    CHECK(summary["steps"].number == entries.back().step);
    CHECK(summary["threads"].number == 2);

    // Snapshot from the saved run: the state at the time, drawn without the run from t = 0.
    const CommandResult snapshot = run_hmps({"snapshot", "--from", whole, "--time", "0.6", "-o",
                                             directory.file("s.png"), "--size", "64x48"});
    INFO(snapshot.err);
    CHECK(snapshot.exit_code == 0);
    CHECK(fs::file_size(directory.file("s.png")) > 0);
    // The state at 0.6 s, the first step at or after it, not the saved run's end.
    const std::size_t at = snapshot.out.find("t = ");
    REQUIRE(at != std::string::npos);
    const double shown = std::strtod(snapshot.out.c_str() + at + 4, nullptr);
    CHECK(shown >= 0.6 - 1e-12);
    CHECK(shown < 0.6 + summary["dt"].number);

    // Another SCENE than the saved run's is refused.
    const CommandResult other = run_hmps({"snapshot", cantilever_path, "--from", whole, "--time",
                                          "0.6", "-o", directory.file("o.png")});
    check_one_line_error(other);
    CHECK_THAT(other.err, Contains("not of " + cantilever_path));

    // A changed scene file is refused, with the scene named; so is a physics --set with --from.
    write_text(scene, source_file("scenes/cantilever.toml") + "\n# edited\n");
    const CommandResult changed = run_hmps({"run", "--resume", cut});
    check_one_line_error(changed);
    CHECK_THAT(changed.err, Contains("changed since this checkpoint was written") &&
                                Contains("cantilever.toml"));
    write_text(scene, source_file("scenes/cantilever.toml"));
    const CommandResult physics =
        run_hmps({"snapshot", "--from", whole, "--time", "0.6", "-o", directory.file("p.png"),
                  "--set", "material.young=1e9"});
    check_one_line_error(physics);
    CHECK_THAT(physics.err, Contains("--set material.young=1e9") && Contains("render.*"));
}

TEST_CASE("resuming or drawing from a directory without checkpoints or a damaged one is refused",
          "[checkpoint][cli][errors]") {
    ScratchDirectory directory;
    const CommandResult none = run_hmps({"run", "--resume", directory.file("nothing")});
    check_one_line_error(none);
    CHECK_THAT(none.err, Contains("--resume") && Contains("no checkpoint index"));
    const CommandResult from =
        run_hmps({"snapshot", "--from", directory.path().string(), "--time", "1", "-o", "x.png"});
    check_one_line_error(from);
    CHECK_THAT(from.err, Contains("--from"));

    fs::create_directories(directory.path() / "checkpoints");
    write_text(directory.file("checkpoints/index.txt"),
               "hmps checkpoints 1\n000000001.ckpt 1 0.1\n");
    write_text(directory.file("checkpoints/000000001.ckpt"), "HMPSCKPT garbage");
    const CommandResult damaged = run_hmps({"run", "--resume", directory.path().string()});
    check_one_line_error(damaged);
    CHECK_THAT(damaged.err, Contains("000000001.ckpt"));
    write_text(directory.file("checkpoints/index.txt"), "something else\n");
    const CommandResult index = run_hmps({"run", "--resume", directory.path().string()});
    check_one_line_error(index);
    CHECK_THAT(index.err, Contains("index.txt:1"));

    const CommandResult with_set =
        run_hmps({"run", "--resume", directory.path().string(), "--set", "shell.spacing=1"});
    check_one_line_error(with_set);
    CHECK_THAT(with_set.err, Contains("--set") && Contains("--resume"));
    const CommandResult interval =
        run_hmps({"run", cantilever_path, "--set", "shell.spacing=1", "--out", directory.file("o"),
                  "--checkpoint-interval", "1e-6"});
    check_one_line_error(interval);
    CHECK_THAT(interval.err,
               Contains("--checkpoint-interval") && Contains("shorter than the step"));
    const CommandResult both =
        run_hmps({"run", "--resume", directory.path().string(), "--checkpoint-interval", "1"});
    check_one_line_error(both);
    CHECK_THAT(both.err, Contains("--checkpoint-interval") && Contains("--resume"));
    const CommandResult no_scene = run_hmps({"run"});
    check_one_line_error(no_scene);
    CHECK_THAT(no_scene.err, Contains("missing SCENE"));
}

TEST_CASE("a static solution is drawn by snapshot and has its own time in the VTK series",
          "[checkpoint][cli][static]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    const CommandResult snapshot = run_hmps({"snapshot", directory.file("beam.toml"), "--time", "1",
                                             "-o", directory.file("beam.png"), "--size", "64x48"});
    INFO(snapshot.err);
    CHECK(snapshot.exit_code == 0);
    CHECK(fs::file_size(directory.file("beam.png")) > 0);
    // The session behind it: solved, the tip deflected, the reference unchanged.
    Session session(directory.file("beam.toml"));
    const std::vector<double> reference = session.state().position;
    session.solve_static();
    REQUIRE(session.static_result());
    CHECK(session.static_result()->converged);
    const int tip = session.run().probes().front().master;
    CHECK(session.state().position[3 * tip + 2] < reference[3 * tip + 2] - 1e-4);
    CHECK(session.summary().static_solve.has_value());

    // Without a load ramp the solution is at t = 1 (the full load), the reference at 0.
    const CommandResult run = run_hmps({"run", directory.file("beam.toml"), "--out",
                                        directory.file("o"), "--vtk", directory.file("vtk"), "-q"});
    REQUIRE(run.exit_code == 0);
    const std::string pvd = read_text(directory.file("vtk/beam.pvd"));
    CHECK_THAT(pvd, Contains("timestep=\"0\"") && Contains("timestep=\"1\""));

    const CommandResult checkpoint = run_hmps({"run", directory.file("beam.toml"), "--out",
                                               directory.file("o"), "--checkpoint-interval", "1"});
    check_one_line_error(checkpoint);
    CHECK_THAT(checkpoint.err, Contains("--checkpoint-interval") && Contains("static"));
}

TEST_CASE("a steered run resumes to the uninterrupted run's bits: its changes are made again and "
          "its pending replay goes on",
          "[checkpoint][live][session][threads]") {
    const auto make_session = [] { return Session(drape_path, {"shell.spacing=0.1"}, 0.45); };
    std::string whole, checkpoint;
    {
        ThreadCount one(1);
        Session session = make_session();
        session.advance_to(0.1);
        session.set("load[0].acceleration", "[0.0, 0.0, -12.0]"); // live
        session.advance_to(0.2);
        session.set("time.safety", "0.5"); // live: a new step and clock segment
        session.advance_to(0.25);
        session.set("material.young", "1.2e6"); // rebuild-keep-state
        // A replayed change still to come when the checkpoint is taken.
        ParameterChange later;
        later.step = session.steps() + 300;
        later.key = "damping.mass";
        later.value = "2.0";
        later.effect = Effect::live;
        session.replay({later}, "later.jsonl");
        session.advance_to(0.31);
        REQUIRE(session.changes().size() == 3);
        checkpoint = saved_bytes(session);
        session.advance_to(session.end_time());
        REQUIRE(session.changes().size() == 4);
        CHECK(session.get("damping.mass") == "2.0");
        whole = saved_bytes(session);
    }
    ThreadCount two(2);
    Session resumed = make_session();
    resumed.restore(ArchiveReader(checkpoint, "checkpoint", checkpoint_format_version));
    CHECK(resumed.get("material.young") == "1200000.0");
    CHECK(resumed.changes().size() == 3);
    resumed.advance_to(resumed.end_time());
    CHECK(resumed.changes().size() == 4);
    CHECK(saved_bytes(resumed) == whole);
}
