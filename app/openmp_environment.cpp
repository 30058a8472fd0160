#include "openmp_environment.hpp"

#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace hmps {

bool may_use_threads(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "run") == 0) return true;
    for (int a = 1; a < argc; ++a) {
        const char* value = nullptr;
        if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc)
            value = argv[a + 1];
        else if (std::strncmp(argv[a], "--threads=", 10) == 0)
            value = argv[a] + 10;
        if (value && std::atol(value) >= 2) return true;
    }
    return false;
}

void settle_openmp_environment(int argc, char** argv) {
    if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;
    if (!may_use_threads(argc, argv)) return;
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
