#include "cli.hpp"

#include "errors.hpp"
#include "output.hpp"
#include "parameters.hpp"
#include "progress.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "scene_setup.hpp"
#include "summary.hpp"

#include <omp.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace hmps {
namespace {

const std::string run_flags = "--set KEY=VALUE, --until T, --out DIR, --threads N, --quiet, --help";

// "--flag VALUE" or "--flag=VALUE": the value, advancing i past it.
std::string flag_value(const std::vector<std::string>& arguments, std::size_t& i,
                       const std::string& flag, const std::string& allowed) {
    const std::string& argument = arguments[i];
    if (argument.size() > flag.size() && argument[flag.size()] == '=')
        return argument.substr(flag.size() + 1);
    if (i + 1 >= arguments.size()) throw InputError(flag + ": missing value; allowed: " + allowed);
    return arguments[++i];
}

double parse_until(const std::string& text) {
    const std::string allowed = "a time in seconds > 0";
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value))
        throw InputError("--until: \"" + text + "\" is not a number; allowed: " + allowed);
    if (value <= 0.0) throw InputError("--until: " + text + " is not > 0; allowed: " + allowed);
    return value;
}

int parse_threads(const std::string& text) {
    const std::string allowed = "an integer >= 1";
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
        throw InputError("--threads: \"" + text + "\" is not an integer; allowed: " + allowed);
    if (value < 1 || value > 4096)
        throw InputError("--threads: " + text + " is out of range; allowed: " + allowed);
    return static_cast<int>(value);
}

Command parse_run(const std::vector<std::string>& arguments) {
    Command command;
    command.kind = CommandKind::run;
    RunOptions& options = command.run;
    bool have_scene = false;
    const auto is_flag = [&](const std::string& argument, const std::string& flag) {
        return argument == flag || argument.starts_with(flag + "=");
    };
    for (std::size_t i = 1; i < arguments.size(); ++i) {
        const std::string& argument = arguments[i];
        if (argument == "--help" || argument == "-h") {
            command.kind = CommandKind::run_help;
            return command;
        } else if (is_flag(argument, "--set")) {
            options.overrides.push_back(
                flag_value(arguments, i, "--set", "KEY=VALUE, e.g. --set shell.spacing=0.5"));
        } else if (is_flag(argument, "--until")) {
            options.until =
                parse_until(flag_value(arguments, i, "--until", "a time in seconds > 0"));
        } else if (is_flag(argument, "--out")) {
            options.out = flag_value(arguments, i, "--out", "a directory");
            if (options.out->empty())
                throw InputError("--out: empty directory name; allowed: a directory");
        } else if (is_flag(argument, "--threads")) {
            options.threads =
                parse_threads(flag_value(arguments, i, "--threads", "an integer >= 1"));
        } else if (argument == "--quiet" || argument == "-q") {
            options.quiet = true;
        } else if (argument.starts_with("-") && argument != "-") {
            throw InputError("run: unknown option " + argument + "; allowed: " + run_flags);
        } else if (have_scene) {
            throw InputError("run: unexpected argument \"" + argument +
                             "\"; allowed: one SCENE file (give overrides with --set)");
        } else {
            options.scene = argument;
            have_scene = true;
        }
    }
    if (!have_scene)
        throw InputError("run: missing SCENE file; allowed: hmps run SCENE [" + run_flags + "]");
    return command;
}

int execute_run(const RunOptions& options, std::ostream& out, std::ostream& err,
                bool stderr_is_terminal) {
    const Scene scene = load_scene(options.scene, options.overrides);
    const double end_time = options.until.value_or(scene.duration);
    const std::filesystem::path directory = options.out.value_or("out/" + scene.name);
    prepare_output_directory(directory);
    if (options.threads) omp_set_num_threads(*options.threads);

    Setup setup = build_setup(scene);
    RunSettings settings;
    settings.dt = setup.dt;
    settings.output_interval =
        scene.output_interval > 0.0 ? scene.output_interval : end_time / 500.0;
    settings.check_interval = scene.check_interval;
    settings.energy_growth = scene.energy_growth;
    settings.safety = scene.safety;
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);

    RunFacts facts;
    facts.lattice = setup.lattice;
    facts.dt_stable = setup.dt_stable;
    facts.end_time = end_time;
    facts.threads = omp_get_max_threads();
    ProgressBar progress(err, end_time, stderr_is_terminal && !options.quiet);
    const auto start = std::chrono::steady_clock::now();
    try {
        // Slices only pace the progress bar; the steps taken are those of one advance_to().
        constexpr int slices = 1000;
        for (int slice = 1; slice <= slices; ++slice) {
            run.advance_to(end_time * slice / slices);
            progress.update(run.state().time, run.state().step);
        }
        run.check();
    } catch (const NumericalFailure& failure) {
        facts.failure = failure.what();
    }
    facts.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();

    const RunSummary summary = summarize_run(scene, run, facts);
    if (!summary.ok) err << "hmps: numerical failure: " << summary.message << "\n";
    write_run_outputs(directory, run.timeseries(), summary);
    if (!options.quiet)
        out << summary_text(summary) << "  outputs in " << directory.string() << "\n";
    return summary.ok ? exit_ok : exit_numerical_failure;
}

} // namespace

Command parse_command_line(const std::vector<std::string>& arguments) {
    if (arguments.empty()) throw InputError("missing command; allowed: run, keys, --help");
    const std::string& first = arguments[0];
    if (first == "--help" || first == "-h" || first == "help")
        return Command{CommandKind::help, {}};
    if (first == "keys") {
        if (arguments.size() > 1)
            throw InputError("keys: unexpected argument \"" + arguments[1] +
                             "\"; allowed: no arguments");
        return Command{CommandKind::keys, {}};
    }
    if (first == "run") return parse_run(arguments);
    throw InputError("unknown command \"" + first + "\"; allowed: run, keys, --help");
}

std::string usage_text() {
    return "hmps - Reissner-Mindlin shells by the Hamiltonian MPS particle method\n"
           "\n"
           "Usage:\n"
           "  hmps run SCENE [options]   simulate a scene file (see `hmps run --help`)\n"
           "  hmps keys                  print every scene key as a Markdown table\n"
           "  hmps --help                this text\n"
           "\n"
           "Exit codes:\n"
           "  0  success\n"
           "  1  internal error (a bug or out of memory)\n"
           "  2  bad input: scene file, --set override, command-line flag or output directory\n"
           "  3  numerical failure detected during the run (outputs up to it are written)\n"
           "\n"
           "Scene files are TOML; scenes/README.md documents them.\n";
}

std::string run_usage_text() {
    return "Usage: hmps run SCENE [--set KEY=VALUE]... [--until T] [--out DIR] [--threads N] "
           "[--quiet]\n"
           "\n"
           "Simulates the scene file SCENE and writes its results.\n"
           "\n"
           "Options:\n"
           "  --set KEY=VALUE  override one scene key before validation, e.g.\n"
           "                   --set shell.spacing=0.5, --set model.rotations=finite,\n"
           "                   --set constraint[0].type=pin, --set probe[1].at=[5,5].\n"
           "                   VALUE is a TOML value (a bare word counts as a string);\n"
           "                   index N == count appends an array entry. Repeatable.\n"
           "  --until T        stop at simulated time T seconds (> 0) instead of\n"
           "                   scene.duration\n"
           "  --out DIR        output directory, created if missing (default out/<scene name>)\n"
           "  --threads N      OpenMP threads (N >= 1; default: OpenMP's choice)\n"
           "  --quiet          no progress bar, no summary on stdout\n"
           "  --help           this text\n"
           "\n"
           "Outputs in DIR (each written completely or not at all):\n"
           "  timeseries.csv   time, energies (kinetic_translational, kinetic_rotational,\n"
           "                   membrane, shear, bending, total), energy_rel_error, linear and\n"
           "                   angular momentum, max_rotation, and <probe>_ux/_uy/_uz per probe,\n"
           "                   at t = 0 and every output.interval\n"
           "  summary.json     status (\"ok\"/\"failed\") and message, sizes, dt, cost, energy\n"
           "                   error, and per probe its master, final displacement, first\n"
           "                   peak and half period\n"
           "\n"
           "Exit codes: 0 ok, 2 bad input, 3 numerical failure (outputs still written),\n"
           "1 internal error. A progress bar is drawn on stderr when it is a terminal.\n";
}

int run_command_line(const std::vector<std::string>& arguments, std::ostream& out,
                     std::ostream& err, bool stderr_is_terminal) {
    try {
        const Command command = parse_command_line(arguments);
        switch (command.kind) {
        case CommandKind::help:
            out << usage_text();
            return exit_ok;
        case CommandKind::run_help:
            out << run_usage_text();
            return exit_ok;
        case CommandKind::keys:
            out << keys_markdown();
            return exit_ok;
        case CommandKind::run:
            return execute_run(command.run, out, err, stderr_is_terminal);
        }
    } catch (const InputError& error) {
        err << "hmps: error: " << error.what() << "\n";
        return exit_bad_input;
    }
    return exit_internal;
}

} // namespace hmps
