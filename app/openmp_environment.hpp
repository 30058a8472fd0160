// How long the OpenMP threads of hmps spin at a barrier before they sleep. libgomp reads
// GOMP_SPINCOUNT and OMP_WAIT_POLICY once, when the program loads, so hmps sets the first
// and starts itself again, unless the user has set either.
#pragma once

#include <string>

namespace hmps {

// Spin iterations at a barrier (tens of microseconds) before the thread sleeps. libgomp's
// default, 300 000, keeps a waiting thread busy for milliseconds: on a shared machine that is
// a core taken from the thread it waits for (the cantilever to t = 5 s on two threads while
// two other jobs ran: 0.57 s at the default, 0.30 s at 1 000, 0.30 s on one thread).
inline constexpr const char* barrier_spin_count = "1000";

// Whether a command line may step on more than one thread: `run` (whose default takes every
// core for a large run) or any command given --threads N with N >= 2. The others step on one
// thread by default and never wait at a barrier.
bool may_use_threads(int argc, char** argv);

// When neither GOMP_SPINCOUNT nor OMP_WAIT_POLICY is set and the command may use threads:
// sets GOMP_SPINCOUNT and executes this program again with the same arguments (does not
// return; the start-up, some 60 ms of loading the libraries, is paid twice). Otherwise, or
// when that fails, returns and the run goes on with what the environment says.
void settle_openmp_environment(int argc, char** argv);

// The barrier policy this process's libgomp read: "GOMP_SPINCOUNT=N", "OMP_WAIT_POLICY=P"
// (both, comma-separated, when both are set) or "libgomp default".
std::string barrier_wait();

} // namespace hmps
