# tests: fuzz. libFuzzer targets, clang only (VFIX_BUILD_FUZZERS=ON):
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
#         -DVFIX_BUILD_FUZZERS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build/fuzz --target fuzz_mesh
#   build/fuzz/tests/fuzz_mesh -dict=tests/fuzz/mesh.dict -max_total_time=60 SCRATCH tests/fuzz/corpus/mesh
#   (SCRATCH first: new inputs go there, not into git)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VFIX_BUILD_FUZZERS needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The mesh code compiled again with coverage instrumentation, as a static
# library: libvfix itself is built without it.
set(_fuzz_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
file(GLOB _mesh_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/engine/geometry/mesh_*.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/*_format.cpp)
add_library(vfix_mesh_fuzzlib STATIC ${_mesh_sources}
  ${PROJECT_SOURCE_DIR}/engine/core/json_writer.cpp
  ${PROJECT_SOURCE_DIR}/engine/core/units.cpp)
target_include_directories(vfix_mesh_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(vfix_mesh_fuzzlib PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
target_compile_options(vfix_mesh_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_mesh fuzz_mesh.cpp)
target_link_libraries(fuzz_mesh PRIVATE vfix_mesh_fuzzlib)
target_compile_options(fuzz_mesh PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_mesh PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_mesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

# Every corpus input once (crash regressions among them): no mutation.
add_test(NAME fuzz_mesh_corpus
  COMMAND fuzz_mesh -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh)
set_tests_properties(fuzz_mesh_corpus PROPERTIES LABELS fuzz TIMEOUT 300)

# The DSL front end (engine/dsl/, and the units, parameter-set and
# did-you-mean code it checks with) compiled again with coverage. The rest
# of libvfix (registry, loader) comes from the shared library, which this
# tree builds with clang too; the instrumented copies in the executable take
# precedence over the library's. The target loads this tree's plugins.
#   cmake --build build/fuzz --target fuzz_dsl
#   build/fuzz/tests/fuzz_dsl -dict=tests/fuzz/dsl.dict -max_total_time=600 SCRATCH \
#         tests/fuzz/corpus/dsl
file(GLOB _dsl_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/dsl/*.cpp)
add_library(vfix_dsl_fuzzlib STATIC ${_dsl_sources}
  ${PROJECT_SOURCE_DIR}/engine/core/units.cpp
  ${PROJECT_SOURCE_DIR}/engine/plugin/params.cpp
  ${PROJECT_SOURCE_DIR}/engine/plugin/suggest.cpp)
target_link_libraries(vfix_dsl_fuzzlib PUBLIC vfix_engine)
target_compile_options(vfix_dsl_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_dsl fuzz_dsl.cpp)
target_link_libraries(fuzz_dsl PRIVATE vfix_dsl_fuzzlib)
vfix_test_paths(fuzz_dsl
  VFIX_FUZZ_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_FUZZ_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_compile_options(fuzz_dsl PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_dsl PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_dsl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
get_property(_fuzz_plugins GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
if(_fuzz_plugins)
  add_dependencies(fuzz_dsl ${_fuzz_plugins})
endif()

add_test(NAME fuzz_dsl_corpus
  COMMAND fuzz_dsl -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/dsl)
set_tests_properties(fuzz_dsl_corpus PROPERTIES LABELS fuzz TIMEOUT 300)

# The exploration bag reader (engine/record/: the reader, the writer the
# corpus was made with, the message codecs) compiled again with coverage.
#   cmake --build build/fuzz --target fuzz_bag
#   build/fuzz/tests/fuzz_bag -dict=tests/fuzz/bag.dict -max_total_time=60 SCRATCH tests/fuzz/corpus/bag
file(GLOB _bag_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/engine/record/bag_*.cpp
  ${PROJECT_SOURCE_DIR}/engine/record/ros_*.cpp)
add_library(vfix_bag_fuzzlib STATIC ${_bag_sources})
target_include_directories(vfix_bag_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(vfix_bag_fuzzlib PUBLIC vfix_sdk)
target_compile_options(vfix_bag_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_bag fuzz_bag.cpp)
target_link_libraries(fuzz_bag PRIVATE vfix_bag_fuzzlib)
target_compile_options(fuzz_bag PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_bag PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_bag PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

add_test(NAME fuzz_bag_corpus
  COMMAND fuzz_bag -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/bag)
set_tests_properties(fuzz_bag_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
# The point-file reader (engine/geometry/point_io.cpp) on the mesh readers
# it builds on, compiled again with coverage.
#   cmake --build build/fuzz --target fuzz_points
#   build/fuzz/tests/fuzz_points -max_total_time=60 SCRATCH tests/fuzz/corpus/points
add_library(vfix_points_fuzzlib STATIC ${_mesh_sources}
  ${PROJECT_SOURCE_DIR}/engine/geometry/point_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/core/json_writer.cpp
  ${PROJECT_SOURCE_DIR}/engine/core/units.cpp)
target_include_directories(vfix_points_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(vfix_points_fuzzlib PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
target_compile_options(vfix_points_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_points fuzz_points.cpp)
target_link_libraries(fuzz_points PRIVATE vfix_points_fuzzlib)
target_compile_options(fuzz_points PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_points PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_points PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

add_test(NAME fuzz_points_corpus
  COMMAND fuzz_points -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/points)
set_tests_properties(fuzz_points_corpus PROPERTIES LABELS fuzz TIMEOUT 300)

# The sawSocketStreamer JSON readers and writers (engine/devio/streamer_json*,
# the impedance they carry) compiled again with coverage.
#   cmake --build build/fuzz --target fuzz_streamer_json
#   build/fuzz/tests/fuzz_streamer_json -max_len=1100 -max_total_time=60 SCRATCH \
#         tests/fuzz/corpus/streamer_json
file(GLOB _streamer_json_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/engine/devio/streamer_json*.cpp)
add_library(vfix_streamer_json_fuzzlib STATIC ${_streamer_json_sources}
  ${PROJECT_SOURCE_DIR}/engine/devio/cartesian_impedance.cpp
  ${PROJECT_SOURCE_DIR}/engine/devio/udp_link.cpp)
target_include_directories(vfix_streamer_json_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(vfix_streamer_json_fuzzlib PUBLIC vfix_sdk)
target_compile_options(vfix_streamer_json_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_streamer_json fuzz_streamer_json.cpp)
target_link_libraries(fuzz_streamer_json PRIVATE vfix_streamer_json_fuzzlib)
target_compile_options(fuzz_streamer_json PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_streamer_json PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_streamer_json PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

add_test(NAME fuzz_streamer_json_corpus
  COMMAND fuzz_streamer_json -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/streamer_json)
set_tests_properties(fuzz_streamer_json_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
# The Cartesian slave's packet decoder (engine/devio/slave_packet.cpp),
# compiled again with coverage; the g++ replay of the same corpus is
# tests/devices/cartesian_slave's vfix_slave_packet_corpus_replay.
#   cmake --build build/fuzz --target fuzz_slave_packet
#   build/fuzz/tests/fuzz_slave_packet -max_len=256 -max_total_time=60 SCRATCH \
#         tests/fuzz/corpus/slave_packet
add_library(vfix_slave_packet_fuzzlib STATIC ${PROJECT_SOURCE_DIR}/engine/devio/slave_packet.cpp)
target_include_directories(vfix_slave_packet_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(vfix_slave_packet_fuzzlib PUBLIC vfix_sdk ZLIB::ZLIB)
target_compile_options(vfix_slave_packet_fuzzlib PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})

add_executable(fuzz_slave_packet fuzz_slave_packet.cpp)
target_link_libraries(fuzz_slave_packet PRIVATE vfix_slave_packet_fuzzlib)
target_compile_options(fuzz_slave_packet PRIVATE -fsanitize=fuzzer ${_fuzz_san})
target_link_options(fuzz_slave_packet PRIVATE -fsanitize=fuzzer ${_fuzz_san})
set_target_properties(fuzz_slave_packet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

add_test(NAME fuzz_slave_packet_corpus
  COMMAND fuzz_slave_packet -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/slave_packet)
set_tests_properties(fuzz_slave_packet_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
