// Ctrl-C (SIGINT) and SIGTERM: the first one asks the run to stop at the end of the current
// step, so that the movie, the PNG and VTK series, the timeseries and the summary are
// completed up to there (exit 128 + signal: 130, 143); a second one aborts at once.
//
// The handler only stores the signal in a lock-free atomic (async-signal-safe); the run loop
// polls it (Run between chunks of steps, the recorder between frames, the static solvers
// through StaticSettings::stop_requested). The abort of a second signal must not leave a
// half-written file under a final name: every output is written under a temporary name that is
// registered here while it exists, and the handler kills the registered child processes
// (ffmpeg) and unlinks the registered temporaries (kill() and unlink() are async-signal-safe),
// then _exit()s. A file under its final name was always renamed there complete.
#pragma once

#include <filesystem>
#include <string>
#include <sys/types.h>

namespace hmps {

// Installs the SIGINT and SIGTERM handlers (main() does, once, before any command runs).
void install_interrupt_handlers();

// The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
int interrupt_signal();
inline bool interrupt_requested() {
    return interrupt_signal() != 0;
}
// Throws Interrupted (errors.hpp) once a signal asked the run to stop.
void throw_if_interrupted();
// "stopped by SIGINT (Ctrl-C)" / "stopped by SIGTERM".
std::string interrupt_text();
// 128 + the signal: 130 for SIGINT, 143 for SIGTERM, as shells report a process it killed.
int interrupted_exit_code();

// What the handler does with the first signal, and its undoing, for tests in this process.
void request_interrupt(int signal);
void clear_interrupt();

// A path the abort of a second signal unlinks while this object lives: a temporary output
// file before it is renamed into place. Register before the file is created.
class AbortCleanup {
  public:
    explicit AbortCleanup(const std::filesystem::path& path);
    ~AbortCleanup();
    AbortCleanup(AbortCleanup&& other) noexcept;
    AbortCleanup& operator=(AbortCleanup&&) = delete;
    AbortCleanup(const AbortCleanup&) = delete;
    AbortCleanup& operator=(const AbortCleanup&) = delete;

  private:
    int slot_ = -1; // -1: not registered (path too long, or every slot taken)
};

// A child process the abort of a second signal kills (SIGKILL) while this object lives.
class AbortKill {
  public:
    explicit AbortKill(pid_t child);
    ~AbortKill();
    AbortKill(const AbortKill&) = delete;
    AbortKill& operator=(const AbortKill&) = delete;

  private:
    int slot_ = -1;
};

// A numbered file series ("<directory>/<prefix>NNNNNN<suffix>", at least six digits) the abort
// of a second signal trims: it unlinks the files numbered from the count written so far up to
// the highest number found before this run wrote any, so an aborted render leaves frames
// 0..n-1 and none of an earlier, longer render's.
class AbortSeriesCleanup {
  public:
    AbortSeriesCleanup(const std::filesystem::path& directory, const std::string& prefix,
                       const std::string& suffix, long long highest_earlier);
    ~AbortSeriesCleanup();
    AbortSeriesCleanup(const AbortSeriesCleanup&) = delete;
    AbortSeriesCleanup& operator=(const AbortSeriesCleanup&) = delete;
    // Files 0..count-1 are this run's, complete under their final names.
    void written(long long count);

  private:
    int slot_ = -1;
};

// A temporary name next to target, unique to this process and call:
// "<name>.<pid>.<counter>.tmp", so concurrent writers of one target never share a file.
std::filesystem::path temporary_path(const std::filesystem::path& target);

} // namespace hmps
