#include "openmp_environment.hpp"

#include <cstdlib>
#include <unistd.h>

namespace hmps {

void settle_openmp_environment(char** argv) {
    if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;
    if (::setenv("GOMP_SPINCOUNT", barrier_spin_count, 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    ::unsetenv("GOMP_SPINCOUNT"); // exec failed: this process's libgomp never saw it
}

std::string barrier_wait() {
    std::string policy;
    for (const char* name : {"GOMP_SPINCOUNT", "OMP_WAIT_POLICY"})
        if (const char* value = std::getenv(name)) {
            // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "," + std::string.
            if (!policy.empty()) policy += ',';
            policy += name;
            policy += '=';
            policy += value;
        }
    return policy.empty() ? "libgomp default" : policy;
}

} // namespace hmps
