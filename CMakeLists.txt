cmake_minimum_required(VERSION 3.25)
project(vfix VERSION 0.1.0 DESCRIPTION "Haptic rendering engine for model-mediated telemanipulation"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VFIX_BUILD_TESTS "Build the test suite" ON)
option(VFIX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VFIX_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(VFIX_TESTS_PER_EXECUTABLE "One ctest test per test executable, not per TEST (the sanitizer presets)" OFF)
set(VFIX_SANITIZE "" CACHE STRING "Sanitizers: '', 'address;undefined' or 'thread'")

include(GNUInstallDirs)
include(cmake/VfixCcache.cmake)
include(cmake/VfixWarnings.cmake)
include(cmake/VfixSanitizers.cmake)

# Layout of a build tree, mirrored by the install tree: bin/vfix finds its
# bundled plugins in ../plugins (build) or ../lib/vfix/plugins (install).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(VFIX_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/plugins)
set(VFIX_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/vfix/plugins)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
# NLopt's C API (libnlopt-dev, which libnlopt-cxx-dev brings): calibration
# and the other optimisers run off the haptic thread.
find_package(NLopt 2.7 REQUIRED CONFIG)

# The libraries that replaced vfix's own copies (docs/architecture.md,
# "Library choices"), each a Debian package; a missing one stops the
# configuration naming the package to install.
macro(vfix_require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "vfix: ${name} not found: install the Debian package "
                        "'${debian_package}' (./build.sh deps installs every dependency)")
  endif()
endmacro()
# zlib's crc32: the Cartesian slave's packet checksum (engine/devio).
vfix_require_package(ZLIB zlib1g-dev)
# libpng: the PNG plots (`vfix register --plot`, engine/cli).
vfix_require_package(PNG libpng-dev)
# Boost.Math (header-only; libboost-dev, which libcgal-dev brings too): the
# study analysis's t, normal and noncentral-t distributions (engine/study).
vfix_require_package(Boost libboost-dev 1.74)
# nlohmann::json: the JSON reports (engine/core/json_writer).
vfix_require_package(nlohmann_json nlohmann-json3-dev 3.11 CONFIG)
# meshoptimizer: the live view decimates meshes over its triangle budget
# for the page (engine/view/display_mesh.cpp; docs/architecture.md says why
# this and not CGAL's edge collapse).
vfix_require_package(meshoptimizer libmeshoptimizer-dev 0.18 CONFIG)

include(cmake/VfixPlugin.cmake)

add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(assets)
# The live view's page (engine/view/web): copied into share/vfix/web.
add_subdirectory(engine/view/web)

if(VFIX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/VfixInstall.cmake)
