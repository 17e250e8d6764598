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
target_link_libraries(vfix_mesh_fuzzlib PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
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
