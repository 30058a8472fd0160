// The one Catch2 main for hmps_tests (CMakeLists links Catch2::Catch2, which has none).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
