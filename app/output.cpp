#include "output.hpp"

#include "errors.hpp"
#include "interrupt.hpp"
#include "json_writer.hpp"
#include "number_format.hpp"
#include "version.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <mutex>
#include <sstream>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hmps {
namespace fs = std::filesystem;

std::string timeseries_csv(const Timeseries& timeseries) {
    std::string text;
    for (std::size_t c = 0; c < timeseries.columns.size(); ++c)
        text += (c == 0 ? "" : ",") + timeseries.columns[c];
    text += '\n';
    for (std::size_t r = 0; r < timeseries.rows(); ++r) {
        const std::span<const double> row = timeseries.row(r);
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (c > 0) text += ',';
            text += format_number(row[c], "%.10g");
        }
        text += '\n';
    }
    return text;
}

std::string summary_json(const RunSummary& s) {
    JsonWriter json;
    json.begin_object();
    json.key("scene").value(s.scene);
    json.key("version").value(build_version());
    json.key("commit").value(build_commit());
    json.key("status").value(s.interrupted ? "interrupted" : s.ok ? "ok" : "failed");
    json.key("message").value(s.message);
    json.key("masters").value(s.masters);
    json.key("slaves").value(s.slaves);
    json.key("spacing").value(s.spacing);
    json.key("spacing_requested").value(s.spacing_requested);
    json.key("geometry").value(s.geometry);
    json.key("cells");
    if (s.cells[2] > 0) // blocks
        json.begin_array().value(s.cells[0]).value(s.cells[1]).value(s.cells[2]).end_array();
    else if (s.cells[0] > 0) // rectangles
        json.begin_array().value(s.cells[0]).value(s.cells[1]).end_array();
    else
        json.null();
    json.key("steps").value(s.steps);
    json.key("dt").value(s.dt);
    json.key("dt_stable").value(s.dt_stable);
    json.key("safety").value(s.safety);
    json.key("rotations").value(s.rotations);
    json.key("rotary_inertia_scaling").value(s.rotary_inertia_scaling);
    json.key("rotary_inertia_reason").value(s.rotary_inertia_reason);
    json.key("director_hourglass").value(s.director_hourglass);
    json.key("threads").value(s.threads);
    json.key("barrier_wait").value(s.barrier_wait);
    json.key("duration").value(s.duration);
    json.key("time_reached").value(s.time_reached);
    json.key("wall_s").value(s.wall_s);
    json.key("master_steps_per_s").value(s.master_steps_per_s);
    json.key("energy_rel_error_max").value(s.energy_rel_error_max);
    json.key("energy_initial").value(s.energy_initial);
    json.key("external_work").value(s.external_work);
    json.key("dissipated").value(s.dissipated);
    if (const auto& r = s.static_solve) {
        json.key("static").begin_object();
        json.key("method").value(r->method);
        json.key("converged").value(r->converged);
        json.key("iterations").value(r->iterations);
        json.key("resets").value(r->resets);
        json.key("load_cuts").value(r->load_cuts);
        json.key("residual").value(r->residual);
        json.key("tolerance").value(r->tolerance);
        json.key("linear").value(r->linear);
        json.key("increment_iterations").value(std::span<const double>(r->increment_iterations));
        json.key("iteration_residuals").value(std::span<const double>(r->iteration_residuals));
        json.end_object();
    }
    json.key("probes").begin_object();
    for (const ProbeSummary& p : s.probes) {
        json.key(p.name).begin_object();
        json.key("master").value(p.master);
        json.key("reference").value(std::span<const double>(p.reference));
        json.key("displacement").value(std::span<const double>(p.displacement));
        json.key("first_peak");
        if (p.first_peak) {
            json.begin_object();
            json.key("value").value(p.first_peak->value);
            json.key("time").value(p.first_peak->time);
            json.end_object();
        } else {
            json.null();
        }
        json.key("half_period_s");
        if (p.half_period)
            json.value(*p.half_period);
        else
            json.null();
        json.key("zero_crossings").value(p.zero_crossings);
        json.end_object();
    }
    json.end_object();
    json.key("changes").begin_array();
    for (const ParameterChange& change : s.changes) {
        json.begin_object();
        json.key("step").value(change.step);
        json.key("time").value(change.time);
        if (change.reset) {
            json.key("action").value("reset");
        } else {
            json.key("key").value(change.key);
            json.key("value").value(change.value);
            json.key("effect").value(effect_name(change.effect));
        }
        json.end_object();
    }
    json.end_array();
    json.end_object();
    return json.str();
}

namespace {

struct HeldLock {
    dev_t device;
    ino_t inode;
    int fd;
};
std::mutex held_locks_mutex;
std::vector<HeldLock> held_locks;

// The process holding a flock on the inode, from /proc/locks ("1: FLOCK  ADVISORY  WRITE
// 1234 08:01:5678 0 EOF"), or 0 when it cannot be told.
long lock_holder(ino_t inode) {
    std::ifstream locks("/proc/locks");
    for (std::string line; std::getline(locks, line);) {
        std::istringstream fields(line);
        std::string number, kind, mode, access, pid, file;
        fields >> number >> kind;
        if (kind == "->") fields >> kind; // a waiter
        fields >> mode >> access >> pid >> file;
        if (kind != "FLOCK") continue;
        const std::size_t colon = file.rfind(':');
        if (colon == std::string::npos || file.substr(colon + 1) != std::to_string(inode)) continue;
        const long holder = std::atol(pid.c_str());
        if (holder > 0 && holder != ::getpid()) return holder;
    }
    return 0;
}

// An exclusive flock on the directory, held until release_output_locks(): a second hmps
// writing the same directory (two renders into one --frames folder would interleave their
// frames, two runs into one --out their timeseries and summaries) is refused.
void lock_directory(const fs::path& directory, const std::string& flag) {
    const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return; // checked as unwritable by the caller
    struct stat status = {};
    if (::fstat(fd, &status) != 0) {
        ::close(fd);
        return;
    }
    std::lock_guard guard(held_locks_mutex);
    for (const HeldLock& held : held_locks)
        if (held.device == status.st_dev && held.inode == status.st_ino) {
            ::close(fd); // this process writes it already (e.g. --out and --vtk the same)
            return;
        }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int reason = errno;
        ::close(fd);
        if (reason != EWOULDBLOCK) return; // a file system without locks: not guarded
        const long holder = lock_holder(status.st_ino);
        throw InputError(
            flag + " " + directory.string() + ": is being written by " +
            (holder > 0 ? "process " + std::to_string(holder) : std::string("another process")) +
            " (another hmps run); allowed: a directory no other run writes to, or "
            "wait until that run ends");
    }
    held_locks.push_back({status.st_dev, status.st_ino, fd});
}

} // namespace

void prepare_output_directory(const fs::path& directory, const std::string& flag,
                              DirectoryWriters writers) {
    const auto fail = [&](const std::string& what) {
        throw InputError(flag + " " + directory.string() + ": " + what +
                         "; allowed: a directory that can be created and written");
    };
    std::error_code error;
    if (fs::exists(directory, error) && !fs::is_directory(directory, error))
        fail(std::string("exists and is not a directory (") + std::strerror(ENOTDIR) + ")");
    fs::create_directories(directory, error);
    if (error) fail("cannot create the directory: " + error.message());
    if (::access(directory.c_str(), W_OK) != 0)
        fail(std::string("cannot write there: ") + std::strerror(errno));
    if (writers == DirectoryWriters::this_run_only) lock_directory(directory, flag);
}

void release_output_locks() {
    std::lock_guard guard(held_locks_mutex);
    for (const HeldLock& held : held_locks)
        ::close(held.fd);
    held_locks.clear();
}

void check_output_file(const fs::path& file, const std::string& flag) {
    std::error_code error;
    if (fs::is_directory(file, error))
        throw InputError(flag + " " + file.string() + ": " + std::strerror(EISDIR) +
                         "; allowed: the name of a file, not of an existing directory");
}

namespace {

// The whole content to path, flushed to disk; false (errno set) on any failure.
bool write_completely(const fs::path& path, const std::string& content) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) return false;
    bool ok = std::fwrite(content.data(), 1, content.size(), file) == content.size();
    ok = ok && std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
    const int saved_errno = errno;
    ok = std::fclose(file) == 0 && ok;
    if (!ok && errno == 0) errno = saved_errno;
    return ok;
}

} // namespace

void write_files(const fs::path& directory, const std::vector<OutputFile>& files) {
    // Unique per process and call: two writers of one directory never share a temporary, and
    // the last complete one wins. Each is registered for removal by an abort (interrupt.hpp).
    std::vector<fs::path> temporaries;
    std::vector<AbortCleanup> cleanups;
    cleanups.reserve(files.size());
    const auto discard_temporaries = [&] {
        std::error_code ignored;
        for (const fs::path& path : temporaries)
            fs::remove(path, ignored);
    };
    for (const OutputFile& file : files) {
        const fs::path temporary = temporary_path(directory / file.name);
        cleanups.emplace_back(temporary);
        if (!write_completely(temporary, file.content)) {
            const std::string reason = std::strerror(errno);
            // The name is this process's own: a partial file there is ours to remove.
            std::error_code ignored;
            fs::remove(temporary, ignored);
            discard_temporaries();
            throw InputError((directory / file.name).string() + ": cannot write " + file.name +
                             ": " + reason + " (earlier results left untouched)");
        }
        temporaries.push_back(temporary);
    }
    for (std::size_t i = 0; i < files.size(); ++i)
        if (std::rename(temporaries[i].c_str(), (directory / files[i].name).c_str()) != 0) {
            const std::string reason = std::strerror(errno);
            discard_temporaries();
            throw InputError((directory / files[i].name).string() + ": cannot replace: " + reason);
        }
}

void write_run_outputs(const fs::path& directory, const Timeseries& timeseries,
                       const RunSummary& summary) {
    write_files(directory, {{"timeseries.csv", timeseries_csv(timeseries)},
                            {"summary.json", summary_json(summary)}});
}

} // namespace hmps
