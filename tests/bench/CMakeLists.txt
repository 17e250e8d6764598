# tests: bench (built when VFIX_BUILD_BENCHMARKS)
find_package(benchmark REQUIRED)

# Closest point per query: CGAL AABB vs plain Embree vs the vfix coherent
# query, 10k..4M triangles, random and trajectory workloads. See
# docs/benchmarks.md for how to run it and what it measured.
add_executable(vfix_geometry_bench geometry_bench.cpp bench_timer.cpp)
target_link_libraries(vfix_geometry_bench PRIVATE vfix_engine benchmark::benchmark)
set_target_properties(vfix_geometry_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Non-rigid coherent point drift at 1k, 5k, 20k points, fast against the
# reference. See docs/registration.md.
add_executable(vfix_cpd_bench cpd_bench.cpp)
target_include_directories(vfix_cpd_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/register)
target_link_libraries(vfix_cpd_bench PRIVATE vfix_engine vfix_sim benchmark::benchmark)
set_target_properties(vfix_cpd_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Closest point on a curve per query, coherent and global: the speed target
# of tests/timing's curve bound.
add_executable(vfix_curve_bench curve_bench.cpp)
target_link_libraries(vfix_curve_bench PRIVATE vfix_engine benchmark::benchmark)
set_target_properties(vfix_curve_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Recorder::push with room and with the ring full: the speed target of
# tests/timing's push bound.
add_executable(vfix_recorder_bench recorder_bench.cpp)
target_link_libraries(vfix_recorder_bench PRIVATE vfix_engine benchmark::benchmark)
vfix_test_paths(vfix_recorder_bench
  VFIX_RECORD_TEST_DIR="${PROJECT_SOURCE_DIR}/tests/unit/record")
set_target_properties(vfix_recorder_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# The guardian's delay from the last heartbeat to the zero on the wire,
# over kills of `vfix run` (docs/devices.md, "The guardian").
add_executable(vfix_guardian_bench guardian_bench.cpp)
target_include_directories(vfix_guardian_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vfix_guardian_bench PRIVATE vfix_engine vfix_emulate)
vfix_test_paths(vfix_guardian_bench VFIX_BINARY="$<TARGET_FILE:vfix>")
get_property(_bench_plugins GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
add_dependencies(vfix_guardian_bench vfix vfix-guardian ${_bench_plugins})
set_target_properties(vfix_guardian_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# The live view's decimation, meshoptimizer against CGAL's edge collapse
# (docs/benchmarks.md, "Decimation for the live view"). Built on request
# only: CGAL's simplification is a heavy translation unit.
add_executable(vfix_decimate_bench EXCLUDE_FROM_ALL decimate_bench.cpp)
target_link_libraries(vfix_decimate_bench PRIVATE vfix_view vfix_engine CGAL::CGAL)
set_target_properties(vfix_decimate_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
target_compile_options(vfix_decimate_bench PRIVATE -Wno-maybe-uninitialized)  # Eigen inside CGAL's quadrics
