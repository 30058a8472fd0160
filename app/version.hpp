// The program's version and the git commit it was built from, for `hmps --version` and
// summary.json. Defined in a source that cmake/version.cmake writes at every build.
#pragma once

#include <string>
#include <string_view>

namespace hmps {

// The release number, e.g. "0.11.0" (HMPS_VERSION in CMakeLists.txt).
std::string_view build_version();
// `git describe --always --dirty` of the source tree at build time (a commit hash, with
// "-dirty" when there were uncommitted changes), or "unknown" outside a git checkout.
std::string_view build_commit();
// "hmps VERSION (commit COMMIT)", the line `hmps --version` prints.
inline std::string version_line() {
    return "hmps " + std::string(build_version()) + " (commit " + std::string(build_commit()) + ")";
}

} // namespace hmps
