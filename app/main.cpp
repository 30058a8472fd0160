// The hmps executable: everything lives in hmps_app; this settles the OpenMP barrier policy,
// installs the SIGINT and SIGTERM handlers (a clean stop at the end of the current step) and
// guards against crashes.
#include "cli.hpp"
#include "interrupt.hpp"
#include "openmp_environment.hpp"

#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <unistd.h>
#include <vector>

int main(int argc, char** argv) {
    hmps::settle_openmp_environment(argc, argv);
    hmps::install_interrupt_handlers();
    try {
        const std::vector<std::string> arguments(argv + 1, argv + argc);
        return hmps::run_command_line(arguments, std::cout, std::cerr,
                                      ::isatty(STDERR_FILENO) == 1);
    } catch (const std::bad_alloc&) {
        std::cerr << "hmps: error: out of memory\n";
    } catch (const std::exception& error) {
        std::cerr << "hmps: internal error: " << error.what() << "\n";
    } catch (...) {
        std::cerr << "hmps: internal error: unknown exception\n";
    }
    return hmps::exit_internal;
}
