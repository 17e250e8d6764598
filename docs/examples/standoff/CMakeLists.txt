# The plugin guide's example (docs/plugin-guide.md): a fixture built outside
# the vfix tree against an installed vfix.
#   cmake -S docs/examples/standoff -B build-standoff -DCMAKE_PREFIX_PATH=/opt/vfix
#   cmake --build build-standoff
cmake_minimum_required(VERSION 3.25)
project(standoff LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(vfix 0.1 REQUIRED)  # gives vfix::sdk and vfix_add_plugin()
vfix_add_plugin(standoff SOURCES standoff.cpp)  # -> build-standoff/standoff.so
target_compile_options(standoff PRIVATE -Wall -Wextra -Wpedantic)  # add -Werror in CI
