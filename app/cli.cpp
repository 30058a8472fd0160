#include "cli.hpp"

#include "commands.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
#include "movie_encoder.hpp"
#include "number_format.hpp"
#include "output.hpp"
#include "parameters.hpp"
#include "serve.hpp"
#include "usage.hpp"
#include "version.hpp"

#include "render/offscreen_context.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace hmps {
namespace {

enum class Flag {
    set,
    until,
    out,
    threads,
    quiet,
    vtk,
    vtk_interval,
    frames,
    fps,
    time_scale,
    size,
    output,
    time,
    checkpoint_interval,
    resume,
    from,
    replay,
    port,
    bind,
    fps_cap,
    quality,
    test_hooks
};

struct FlagSpec {
    Flag flag;
    std::string_view name;
    std::string_view alias; // a short form, or empty
    bool takes_value;
    std::string_view allowed; // for "missing value" errors
};

constexpr FlagSpec flag_specs[] = {
    {Flag::set, "--set", "", true, "KEY=VALUE, e.g. --set shell.spacing=0.5"},
    {Flag::until, "--until", "", true, "a time in seconds > 0"},
    {Flag::out, "--out", "", true, "a directory"},
    {Flag::threads, "--threads", "", true, "an integer >= 1"},
    {Flag::quiet, "--quiet", "-q", false, ""},
    {Flag::vtk, "--vtk", "", true, "a directory"},
    {Flag::vtk_interval, "--vtk-interval", "", true, "a time in seconds > 0"},
    {Flag::frames, "--frames", "", true, "a directory"},
    {Flag::fps, "--fps", "", true, "frames per second > 0"},
    {Flag::time_scale, "--time-scale", "", true, "simulated seconds per movie second > 0"},
    {Flag::size, "--size", "", true, "WxH in pixels, e.g. 1280x720"},
    {Flag::output, "--output", "-o", true, "a file"},
    {Flag::time, "--time", "", true, "a time in seconds >= 0"},
    {Flag::checkpoint_interval, "--checkpoint-interval", "", true, "a time in seconds > 0"},
    {Flag::resume, "--resume", "", true, "the output directory of a checkpointed run"},
    {Flag::from, "--from", "", true, "the output directory of a checkpointed run"},
    {Flag::replay, "--replay", "", true, "a changes.jsonl file written by a run"},
    {Flag::port, "--port", "", true, "a TCP port 0..65535 (0: any free port)"},
    {Flag::bind, "--bind", "", true, "an IP address to listen on, e.g. 127.0.0.1"},
    {Flag::fps_cap, "--fps-cap", "", true, "frames per second 1..120"},
    {Flag::quality, "--quality", "", true, "a JPEG quality 50..95"},
    {Flag::test_hooks, "--test-hooks", "", false, ""},
};

const FlagSpec& spec_of(Flag flag) {
    return *std::find_if(std::begin(flag_specs), std::end(flag_specs),
                         [&](const FlagSpec& spec) { return spec.flag == flag; });
}

std::vector<Flag> flags_of(CommandKind kind) {
    using enum Flag;
    switch (kind) {
    case CommandKind::run:
        return {set,    until, out, threads, quiet, vtk, vtk_interval, checkpoint_interval,
                resume, replay};
    case CommandKind::render:
        return {frames, set, until, fps, time_scale, size, out, vtk, threads, quiet, from};
    case CommandKind::record:
        return {output, set, until, fps, time_scale, size, out, vtk, threads, quiet, from};
    case CommandKind::snapshot:
        return {time, output, set, size, threads, quiet, from};
    case CommandKind::serve:
        return {port,  bind,    size,    out,        set,        threads,
                until, fps_cap, quality, time_scale, test_hooks, quiet};
    default:
        return {};
    }
}

std::string command_name(CommandKind kind) {
    switch (kind) {
    case CommandKind::run:
        return "run";
    case CommandKind::render:
        return "render";
    case CommandKind::record:
        return "record";
    case CommandKind::snapshot:
        return "snapshot";
    case CommandKind::serve:
        return "serve";
    default:
        return "";
    }
}

std::string flag_list(CommandKind kind) {
    std::string text;
    for (Flag flag : flags_of(kind))
        text += std::string(spec_of(flag).name) + ", ";
    return text + "--help";
}

double parse_number(const std::string& flag, const std::string& text, const std::string& allowed) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value))
        throw InputError(flag + ": \"" + text + "\" is not a number; allowed: " + allowed);
    return value;
}

double parse_time(const std::string& flag, const std::string& text, bool zero_allowed) {
    const std::string allowed = zero_allowed ? "a time in seconds >= 0" : "a time in seconds > 0";
    const double value = parse_number(flag, text, allowed);
    if (value < 0.0 || (value == 0.0 && !zero_allowed))
        throw InputError(flag + ": " + text + " is out of range; allowed: " + allowed);
    return value;
}

long parse_integer(const std::string& flag, const std::string& text, const std::string& allowed) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
        throw InputError(flag + ": \"" + text + "\" is not an integer; allowed: " + allowed);
    return value;
}

int parse_threads(const std::string& text) {
    const std::string allowed = "an integer >= 1";
    const long value = parse_integer("--threads", text, allowed);
    if (value < 1 || value > 4096)
        throw InputError("--threads: " + text + " is out of range; allowed: " + allowed);
    return static_cast<int>(value);
}

// A flag that stands for a number-valued scene key: checked against the key's range now, so
// the error names the flag, then passed on as an override of the key.
std::string key_override(const std::string& flag, const std::string& text, std::string_view key) {
    const KeySpec& spec = key_spec(scene_key_table(), key);
    const std::string allowed = allowed_values(spec);
    const double value = parse_number(flag, text, allowed);
    if (!within_limits(spec, value))
        throw InputError(flag + ": " + text + " is out of range; allowed: " + allowed);
    return std::string(key) + "=" + format_number(value, "%.17g");
}

// --size WxH: one override each for render.width and render.height.
std::vector<std::string> size_overrides(const std::string& text) {
    const KeySpec& width = key_spec(scene_key_table(), "render.width");
    const std::string allowed = "WxH in pixels, each " + allowed_values(width) + ", e.g. 1280x720";
    const std::size_t x = text.find('x');
    if (x == std::string::npos)
        throw InputError("--size: \"" + text + "\" is not WxH; allowed: " + allowed);
    std::vector<std::string> overrides;
    for (const auto& [part, key] : {std::pair{text.substr(0, x), "render.width"},
                                    std::pair{text.substr(x + 1), "render.height"}}) {
        const long pixels = parse_integer("--size", part, allowed);
        if (!within_limits(width, static_cast<double>(pixels)))
            throw InputError("--size: " + text + " is out of range; allowed: " + allowed);
        overrides.push_back(std::string(key) + "=" + std::to_string(pixels));
    }
    return overrides;
}

std::string non_empty(const std::string& flag, const std::string& text, std::string_view allowed) {
    if (text.empty()) throw InputError(flag + ": empty name; allowed: " + std::string(allowed));
    return text;
}

// The flag an argument names ("--until", "--until=2", "-o"), or nullptr.
const FlagSpec* named_flag(const std::string& argument) {
    for (const FlagSpec& spec : flag_specs) {
        for (std::string_view name : {spec.name, spec.alias})
            if (!name.empty() &&
                (argument == name ||
                 (spec.takes_value && argument.starts_with(std::string(name) + "="))))
                return &spec;
    }
    return nullptr;
}

// "--flag VALUE" or "--flag=VALUE": the value, advancing i past it.
std::string flag_value(const std::vector<std::string>& arguments, std::size_t& i,
                       const FlagSpec& spec) {
    const std::string& argument = arguments[i];
    const std::size_t equals = argument.find('=');
    if (equals != std::string::npos) return argument.substr(equals + 1);
    if (i + 1 >= arguments.size())
        throw InputError(std::string(spec.name) +
                         ": missing value; allowed: " + std::string(spec.allowed));
    return arguments[++i];
}

void apply_flag(const FlagSpec& spec, const std::string& value, CommandKind kind,
                CommandOptions& options) {
    const std::string flag(spec.name);
    switch (spec.flag) {
    case Flag::set:
        options.overrides.push_back(value);
        break;
    case Flag::until:
        options.until = parse_time(flag, value, false);
        break;
    case Flag::out:
        options.out = non_empty(flag, value, spec.allowed);
        break;
    case Flag::threads:
        options.threads = parse_threads(value);
        break;
    case Flag::quiet:
        options.quiet = true;
        break;
    case Flag::vtk:
        options.vtk = non_empty(flag, value, spec.allowed);
        break;
    case Flag::vtk_interval:
        options.vtk_interval = parse_time(flag, value, false);
        break;
    case Flag::frames:
        options.frames = non_empty(flag, value, spec.allowed);
        break;
    case Flag::fps:
        options.overrides.push_back(key_override(flag, value, "render.fps"));
        break;
    case Flag::time_scale:
        options.overrides.push_back(key_override(flag, value, "render.time_scale"));
        break;
    case Flag::size:
        for (std::string& size : size_overrides(value))
            options.overrides.push_back(std::move(size));
        break;
    case Flag::output:
        options.output = non_empty("-o", value, spec.allowed);
        check_output_file(*options.output, "-o");
        if (kind == CommandKind::record) movie_format(*options.output);
        if (kind == CommandKind::snapshot &&
            std::filesystem::path(*options.output).extension() != ".png")
            throw InputError("-o " + value +
                             ": not a .png file; allowed: a file name ending in "
                             ".png");
        break;
    case Flag::time:
        options.time = parse_time(flag, value, true);
        break;
    case Flag::checkpoint_interval:
        options.checkpoint_interval = parse_time(flag, value, false);
        break;
    case Flag::resume:
        options.resume = non_empty(flag, value, spec.allowed);
        break;
    case Flag::from:
        options.from = non_empty(flag, value, spec.allowed);
        break;
    case Flag::replay:
        options.replay = non_empty(flag, value, spec.allowed);
        break;
    case Flag::port: {
        const long port = parse_integer(flag, value, std::string(spec.allowed));
        if (port < 0 || port > 65535)
            throw InputError(flag + ": " + value +
                             " is out of range; allowed: " + std::string(spec.allowed));
        options.port = static_cast<int>(port);
        break;
    }
    case Flag::bind:
        options.bind = non_empty(flag, value, spec.allowed);
        break;
    case Flag::fps_cap: {
        const double fps = parse_number(flag, value, std::string(spec.allowed));
        if (fps < 1.0 || fps > 120.0)
            throw InputError(flag + ": " + value +
                             " is out of range; allowed: " + std::string(spec.allowed));
        options.fps_cap = fps;
        break;
    }
    case Flag::quality: {
        const long quality = parse_integer(flag, value, std::string(spec.allowed));
        if (quality < 50 || quality > 95)
            throw InputError(flag + ": " + value +
                             " is out of range; allowed: " + std::string(spec.allowed));
        options.quality = static_cast<int>(quality);
        break;
    }
    case Flag::test_hooks:
        options.test_hooks = true;
        break;
    }
}

void require(bool given, CommandKind kind, const std::string& what) {
    if (!given)
        throw InputError(command_name(kind) + ": missing " + what + "; allowed: hmps " +
                         command_name(kind) + " SCENE " + what + " [options] (see hmps " +
                         command_name(kind) + " --help)");
}

Command parse_command(CommandKind kind, const std::vector<std::string>& arguments) {
    Command command;
    command.kind = kind;
    CommandOptions& options = command.options;
    const std::vector<Flag> allowed = flags_of(kind);
    const std::string name = command_name(kind);
    bool have_scene = false;
    for (std::size_t i = 1; i < arguments.size(); ++i) {
        const std::string& argument = arguments[i];
        if (argument == "--help" || argument == "-h") {
            command.help = true;
            return command;
        }
        const FlagSpec* spec = named_flag(argument);
        if (spec && std::find(allowed.begin(), allowed.end(), spec->flag) != allowed.end()) {
            const std::string value = spec->takes_value ? flag_value(arguments, i, *spec) : "";
            apply_flag(*spec, value, kind, options);
        } else if (argument.starts_with("-") && argument != "-") {
            throw InputError(name + ": unknown option " + argument +
                             "; allowed: " + flag_list(kind));
        } else if (have_scene) {
            throw InputError(name + ": unexpected argument \"" + argument +
                             "\"; allowed: one SCENE file (give overrides with --set)");
        } else {
            options.scene = argument;
            have_scene = true;
        }
    }
    // --resume and --from take the scene from the saved run.
    if (!have_scene && !options.resume && !options.from)
        throw InputError(name + ": missing SCENE file; allowed: hmps " + name + " SCENE [" +
                         flag_list(kind) + "]");
    if (kind == CommandKind::render) require(options.frames.has_value(), kind, "--frames DIR");
    if (kind == CommandKind::record) require(options.output.has_value(), kind, "-o FILE");
    if (kind == CommandKind::snapshot) {
        require(options.time.has_value(), kind, "--time T");
        require(options.output.has_value(), kind, "-o FILE");
    }
    return command;
}

const std::string commands = "run, render, record, snapshot, serve, keys, --help, --version";

} // namespace

Command parse_command_line(const std::vector<std::string>& arguments) {
    if (arguments.empty()) throw InputError("missing command; allowed: " + commands);
    const std::string& first = arguments[0];
    if (first == "--help" || first == "-h" || first == "help") return Command{};
    if (first == "--version" || first == "version") {
        if (arguments.size() > 1)
            throw InputError(first + ": unexpected argument \"" + arguments[1] +
                             "\"; allowed: no arguments");
        Command command;
        command.kind = CommandKind::version;
        return command;
    }
    if (first == "keys") {
        if (arguments.size() > 2)
            throw InputError("keys: unexpected argument \"" + arguments[2] +
                             "\"; allowed: hmps keys [PATTERN], hmps keys --help");
        Command command;
        command.kind = CommandKind::keys;
        if (arguments.size() == 2) {
            if (arguments[1] == "--help" || arguments[1] == "-h")
                command.help = true;
            else if (arguments[1].starts_with("-"))
                throw InputError("keys: unknown flag \"" + arguments[1] +
                                 "\"; allowed: PATTERN, --help");
            else
                command.options.key_pattern = arguments[1];
        }
        return command;
    }
    for (CommandKind kind : {CommandKind::run, CommandKind::render, CommandKind::record,
                             CommandKind::snapshot, CommandKind::serve})
        if (first == command_name(kind)) return parse_command(kind, arguments);
    throw InputError("unknown command \"" + first + "\"; allowed: " + commands);
}

int run_command_line(const std::vector<std::string>& arguments, std::ostream& out,
                     std::ostream& err, bool stderr_is_terminal) {
    // The output directories a command locked are free again when it returns.
    struct ReleaseLocks {
        ~ReleaseLocks() { release_output_locks(); }
    } release_locks;
    try {
        const Command command = parse_command_line(arguments);
        if (command.kind == CommandKind::help) {
            out << usage_text();
            return exit_ok;
        }
        if (command.kind == CommandKind::version) {
            out << version_line() << "\n";
            return exit_ok;
        }
        if (command.kind == CommandKind::keys) {
            const std::string& pattern = command.options.key_pattern;
            if (command.help) {
                out << command_usage_text("keys");
                return exit_ok;
            }
            if (!any_key_matches(pattern))
                throw InputError("keys: no key matches \"" + pattern +
                                 "\"; allowed: a part of a key (damping) or a glob "
                                 "(load.*, *.friction)");
            out << keys_markdown(pattern);
            return exit_ok;
        }
        if (command.help) {
            out << command_usage_text(command_name(command.kind));
            return exit_ok;
        }
        const Console console{out, err, stderr_is_terminal && !command.options.quiet};
        switch (command.kind) {
        case CommandKind::run:
            return execute_run(command.options, console);
        case CommandKind::render:
            return execute_render(command.options, console);
        case CommandKind::record:
            return execute_record(command.options, console);
        case CommandKind::snapshot:
            return execute_snapshot(command.options, console);
        case CommandKind::serve:
            return execute_serve(command.options, console);
        default:
            break;
        }
    } catch (const InputError& error) {
        err << "hmps: error: " << error.what() << "\n";
        return exit_bad_input;
    } catch (const Interrupted& error) {
        // Before the run loop took over (the outputs of a run are written by the command).
        err << "hmps: " << error.what() << "; nothing written\n";
        return interrupted_exit_code();
    } catch (const render::RenderError& error) {
        err << "hmps: error: cannot render: " << error.what() << "\n";
        return exit_internal;
    }
    return exit_internal;
}

} // namespace hmps
