cmake_minimum_required(VERSION 3.25)
project(hmps LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

option(HMPS_WERROR "Treat compiler warnings as errors" OFF)
if(HMPS_WERROR)
  add_compile_options(-Werror)
endif()
# A comma-separated list of sanitizers for every target, e.g. address,undefined (scripts/test
# --sanitize builds build-san with it). Off by default: the suite runs several times slower.
set(HMPS_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), e.g. address,undefined")
if(HMPS_SANITIZE)
  add_compile_options(-fsanitize=${HMPS_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HMPS_SANITIZE})
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)

# engine/: the pure simulation library (no I/O, no printing, no graphics).
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/*.cpp)
add_library(hmps_engine STATIC ${ENGINE_SOURCES})
target_include_directories(hmps_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hmps_engine PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
# The slave pass's lanes (4 doubles) pass between inline helpers that GCC compiles for the
# default target too; it warns that such a vector's ABI differs with AVX, which matters only
# across libraries built by different compilers, never inside this file.
set_source_files_properties(${CMAKE_SOURCE_DIR}/engine/kernel.cpp PROPERTIES COMPILE_OPTIONS
                            -Wno-psabi)

# app/: scene files, command line, run loop and outputs. main.cpp is kept out of the
# library so the tests can drive everything else in-process.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_SOURCE_DIR}/app/main.cpp)
add_library(hmps_app STATIC ${APP_SOURCES})
target_link_libraries(hmps_app PUBLIC hmps_engine tomlplusplus::tomlplusplus)

# The version and git commit that `hmps --version` and summary.json report (app/version.hpp).
# The hmps_version target runs cmake/version.cmake at every build, which rewrites the generated
# source only when `git describe --always --dirty` changes: a new HEAD or an edited tree relinks
# hmps without a reconfigure, an unchanged one recompiles nothing.
set(HMPS_VERSION "0.13.0")
set(HMPS_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(hmps_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${HMPS_VERSION}
          -DOUTPUT=${HMPS_VERSION_SOURCE} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${HMPS_VERSION_SOURCE}
  COMMENT "Reading the git commit for hmps --version")
target_sources(hmps_app PRIVATE ${HMPS_VERSION_SOURCE})
add_dependencies(hmps_app hmps_version)

# The page `hmps serve` hands out (app/web_assets.hpp), compiled in from assets/web/ so the
# server reads no web root from disk; regenerated whenever one of the three files changes.
set(HMPS_WEB_FILES ${CMAKE_SOURCE_DIR}/assets/web/index.html ${CMAKE_SOURCE_DIR}/assets/web/app.js
    ${CMAKE_SOURCE_DIR}/assets/web/app.css)
set(HMPS_WEB_SOURCE ${CMAKE_BINARY_DIR}/generated/web_assets.cpp)
add_custom_command(OUTPUT ${HMPS_WEB_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DPAGE=${CMAKE_SOURCE_DIR}/assets/web/index.html
          -DSCRIPT=${CMAKE_SOURCE_DIR}/assets/web/app.js -DSTYLE=${CMAKE_SOURCE_DIR}/assets/web/app.css
          -DOUTPUT=${HMPS_WEB_SOURCE} -P ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${HMPS_WEB_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding the web page (assets/web/)")
target_sources(hmps_app PRIVATE ${HMPS_WEB_SOURCE})

add_executable(hmps app/main.cpp)
target_link_libraries(hmps PRIVATE hmps_app)

# render/: off-screen OpenGL frames of a Model and State (OSMesa core profile, GLSL 330, Dear
# ImGui text). Links OSMesa and never libGL: with both, GL calls reach libGL's dispatch instead
# of OSMesa's context and every frame comes out black.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glm REQUIRED)
# Debian ships the OpenGL 3 backend prebuilt in libimgui.a, but that copy loads GL through its
# own loader, which fails under OSMesa; this source is compiled against OSMesa's GL instead.
set(HMPS_IMGUI_OPENGL3_BACKEND /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp
    CACHE FILEPATH "Dear ImGui's imgui_impl_opengl3.cpp")
if(NOT EXISTS ${HMPS_IMGUI_OPENGL3_BACKEND})
  message(FATAL_ERROR "imgui_impl_opengl3.cpp not found at ${HMPS_IMGUI_OPENGL3_BACKEND} (libimgui-dev)")
endif()
set_source_files_properties(${HMPS_IMGUI_OPENGL3_BACKEND} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_SOURCE_DIR}/render/gl.hpp;-isystem;${IMGUI_INCLUDEDIR}/backends")
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.cpp)
add_library(hmps_render STATIC ${RENDER_SOURCES} ${HMPS_IMGUI_OPENGL3_BACKEND})
target_link_libraries(hmps_render PUBLIC hmps_engine glm::glm PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI)
# Frames for `hmps serve` are JPEG (render/jpeg.cpp); ImGui is public for app/'s controls panel.
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
target_link_libraries(hmps_render PRIVATE PkgConfig::TURBOJPEG PUBLIC PkgConfig::IMGUI)
# app/ draws its frames through render/, and encodes them on a thread of its own.
find_package(Threads REQUIRED)
target_link_libraries(hmps_app PUBLIC hmps_render Threads::Threads)
# `hmps serve`: Boost.Beast (header-only; only app/web_server.cpp and the tests' client include
# it) and nlohmann/json for the messages clients send.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(hmps_app PUBLIC Boost::headers nlohmann_json::nlohmann_json)

add_executable(hmps_throughput bench/throughput.cpp)
target_link_libraries(hmps_throughput PRIVATE hmps_engine)

add_executable(hmps_render_benchmark bench/render_benchmark.cpp)
target_link_libraries(hmps_render_benchmark PRIVATE hmps_render)

# A WebSocket client that streams from a running `hmps serve` as a browser would and prints
# frames/s and the input-to-frame latency (bench/serve).
add_executable(hmps_serve_client bench/serve_client.cpp tests/websocket_client.cpp)
target_include_directories(hmps_serve_client PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(hmps_serve_client PRIVATE hmps_app)

# The frame thread's costs in `hmps serve`: interactive draws with the controls, JPEG encoding.
add_executable(hmps_serve_frame_benchmark bench/serve_frame_benchmark.cpp)
target_link_libraries(hmps_serve_frame_benchmark PRIVATE hmps_app)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(hmps_tests ${TEST_SOURCES})
  target_link_libraries(hmps_tests PRIVATE hmps_app hmps_render Catch2::Catch2)
  target_compile_definitions(hmps_tests PRIVATE
    HMPS_EXECUTABLE="$<TARGET_FILE:hmps>"
    HMPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(hmps_tests hmps)
  # ctest runs tests side by side; spinning OpenMP workers of one test would starve the
  # others on a 2-core machine (a 0.1 s test took 10 s), so idle workers sleep instead.
  catch_discover_tests(hmps_tests PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  # The page in headless Chromium (tests/browser/, SERVE.md §6): browser_page against a fake
  # server in node (the page's own logic), browser_e2e against a real `hmps serve`. Each exits
  # 77, which ctest shows as skipped, when Chromium or the npm packages (scripts/setup
  # --browser) are missing; node is looked up when the test runs (node_or_skip.sh), so a
  # missing node is a skip too, not a "could not find executable" failure.
  set(HMPS_NODE_OR_SKIP sh ${CMAKE_SOURCE_DIR}/tests/browser/node_or_skip.sh)
  add_test(NAME browser_page COMMAND ${HMPS_NODE_OR_SKIP} ${CMAKE_SOURCE_DIR}/tests/browser/page.mjs)
  add_test(NAME browser_e2e COMMAND ${HMPS_NODE_OR_SKIP} ${CMAKE_SOURCE_DIR}/tests/browser/e2e.mjs
                                    $<TARGET_FILE:hmps>)
  set_tests_properties(browser_page PROPERTIES SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 60)
  # Alone (RUN_SERIAL): the server, Chromium's software decoding and the simulation share the
  # cores, and the frame rate and latency it prints should not measure other tests.
  set_tests_properties(browser_e2e PROPERTIES SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 120
                       RUN_SERIAL TRUE ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()

# Shell against 3-D solid on the seed's cantilever (issue 5): nice ./build/hmps_shell_vs_solid
add_executable(hmps_shell_vs_solid bench/shell_vs_solid.cpp)
target_link_libraries(hmps_shell_vs_solid PRIVATE hmps_engine)

# Square-plate triangle meshes for bench/locking (bench/plate_meshes.hpp), written as OBJ files.
add_executable(hmps_plate_mesh bench/plate_mesh.cpp)
