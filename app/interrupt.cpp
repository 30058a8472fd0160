#include "interrupt.hpp"

#include "errors.hpp"

#include <atomic>
#include <climits>
#include <csignal>
#include <cstring>
#include <time.h>
#include <unistd.h>

namespace hmps {
namespace {

std::atomic<int> pending_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

// Slots the handler reads; filled and emptied by any thread. A slot's path is complete when
// its state is `ready`. A handler that races with a thread refilling a slot can read a mix of
// two paths, but every path a slot ever holds is a temporary ending in ".tmp", so the mix is
// at worst a temporary name too.
enum SlotState : int { free_slot = 0, filling = 1, ready = 2 };
constexpr int cleanup_slots = 64;
struct CleanupSlot {
    std::atomic<int> state{free_slot};
    char path[PATH_MAX] = {};
};
CleanupSlot cleanup[cleanup_slots];

constexpr int child_slots = 8;
std::atomic<pid_t> children[child_slots];
static_assert(std::atomic<pid_t>::is_always_lock_free);

constexpr int series_slots = 4;
struct SeriesSlot {
    std::atomic<int> state{free_slot};
    char prefix[PATH_MAX] = {}; // "<directory>/<prefix>"
    char suffix[32] = {};
    std::atomic<long long> first_stale{0};
    long long highest_earlier = -1;
};
SeriesSlot series[series_slots];

// "<prefix>NNNNNN<suffix>" into path (PATH_MAX + 64 bytes), with no library call that is not
// async-signal-safe.
void series_file(const SeriesSlot& slot, long long number, char* path) {
    std::size_t length = 0;
    for (const char* c = slot.prefix; *c; ++c)
        path[length++] = *c;
    char digits[24];
    int count = 0;
    do {
        digits[count++] = static_cast<char>('0' + number % 10);
        number /= 10;
    } while (number > 0);
    for (int pad = count; pad < 6; ++pad)
        path[length++] = '0';
    while (count > 0)
        path[length++] = digits[--count];
    for (const char* c = slot.suffix; *c; ++c)
        path[length++] = *c;
    path[length] = '\0';
}

// A second signal while the first is being honoured: no more waiting for the end of a step.
[[noreturn]] void abort_now(int signal) {
    for (std::atomic<pid_t>& child : children) {
        const pid_t pid = child.load(std::memory_order_acquire);
        if (pid > 0) ::kill(pid, SIGKILL);
    }
    // Another thread (the encoder's) may be creating a registered temporary right now, after
    // its slot was registered and after a first unlink: unlink the registered paths again a
    // few times over 30 ms (nanosleep is async-signal-safe) so that no temporary survives.
    for (int pass = 0; pass < 4; ++pass) {
        for (CleanupSlot& slot : cleanup)
            if (slot.state.load(std::memory_order_acquire) == ready) ::unlink(slot.path);
        const timespec pause = {0, 10'000'000};
        if (pass < 3) ::nanosleep(&pause, nullptr);
    }
    char path[PATH_MAX + 64];
    for (SeriesSlot& slot : series) {
        if (slot.state.load(std::memory_order_acquire) != ready) continue;
        for (long long n = slot.first_stale.load(); n <= slot.highest_earlier; ++n) {
            series_file(slot, n, path);
            ::unlink(path);
        }
    }
    static const char message[] = "\nhmps: aborted by a second signal; temporary files removed\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(128 + signal);
}

void on_signal(int signal) {
    int none = 0;
    if (!pending_signal.compare_exchange_strong(none, signal)) abort_now(signal);
}

} // namespace

void install_interrupt_handlers() {
    struct sigaction action = {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    // Restarted system calls: a signal must not turn a file write or a wait into an error.
    action.sa_flags = SA_RESTART;
    for (int signal : {SIGINT, SIGTERM})
        ::sigaction(signal, &action, nullptr);
}

int interrupt_signal() {
    return pending_signal.load(std::memory_order_relaxed);
}

void throw_if_interrupted() {
    if (interrupt_requested()) throw Interrupted(interrupt_text());
}

std::string interrupt_text() {
    const int signal = interrupt_signal();
    if (signal == SIGINT) return "stopped by SIGINT (Ctrl-C)";
    if (signal == SIGTERM) return "stopped by SIGTERM";
    return "stopped by signal " + std::to_string(signal);
}

int interrupted_exit_code() {
    return 128 + interrupt_signal();
}

void request_interrupt(int signal) {
    pending_signal.store(signal);
}

void clear_interrupt() {
    pending_signal.store(0);
}

AbortCleanup::AbortCleanup(const std::filesystem::path& path) {
    const std::string& text = path.native();
    if (text.size() >= PATH_MAX) return;
    for (int s = 0; s < cleanup_slots; ++s) {
        int expected = free_slot;
        if (!cleanup[s].state.compare_exchange_strong(expected, filling)) continue;
        std::memcpy(cleanup[s].path, text.c_str(), text.size() + 1);
        cleanup[s].state.store(ready, std::memory_order_release);
        slot_ = s;
        return;
    }
}

AbortCleanup::AbortCleanup(AbortCleanup&& other) noexcept : slot_(other.slot_) {
    other.slot_ = -1;
}

AbortCleanup::~AbortCleanup() {
    if (slot_ >= 0) cleanup[slot_].state.store(free_slot, std::memory_order_release);
}

AbortKill::AbortKill(pid_t child) {
    for (int s = 0; s < child_slots; ++s) {
        pid_t expected = 0;
        if (children[s].compare_exchange_strong(expected, child)) {
            slot_ = s;
            return;
        }
    }
}

AbortKill::~AbortKill() {
    if (slot_ >= 0) children[slot_].store(0, std::memory_order_release);
}

AbortSeriesCleanup::AbortSeriesCleanup(const std::filesystem::path& directory,
                                       const std::string& prefix, const std::string& suffix,
                                       long long highest_earlier) {
    const std::string start = (directory / prefix).native();
    if (highest_earlier < 0 || start.size() >= PATH_MAX || suffix.size() >= sizeof series[0].suffix)
        return;
    for (int s = 0; s < series_slots; ++s) {
        int expected = free_slot;
        if (!series[s].state.compare_exchange_strong(expected, filling)) continue;
        std::memcpy(series[s].prefix, start.c_str(), start.size() + 1);
        std::memcpy(series[s].suffix, suffix.c_str(), suffix.size() + 1);
        series[s].first_stale.store(0);
        series[s].highest_earlier = highest_earlier;
        series[s].state.store(ready, std::memory_order_release);
        slot_ = s;
        return;
    }
}

AbortSeriesCleanup::~AbortSeriesCleanup() {
    if (slot_ >= 0) series[slot_].state.store(free_slot, std::memory_order_release);
}

void AbortSeriesCleanup::written(long long count) {
    if (slot_ >= 0) series[slot_].first_stale.store(count, std::memory_order_release);
}

std::filesystem::path temporary_path(const std::filesystem::path& target) {
    static std::atomic<unsigned long long> counter{0};
    std::string suffix = ".";
    suffix += std::to_string(::getpid());
    suffix += '.';
    suffix += std::to_string(++counter);
    suffix += ".tmp";
    std::filesystem::path path = target;
    path += suffix;
    return path;
}

} // namespace hmps
