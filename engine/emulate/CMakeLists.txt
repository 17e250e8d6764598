# Device emulators: the far end of each networked device's protocol on
# loopback (the dVRK's sawSocketStreamer and arm, the Simulink slave), run
# by `vfix emulate` and in-process by the tests. On devio (the same wire
# code the plugins use) and sim (the same arm and stage the simulated
# devices run), so that a script behaves alike against either.
file(GLOB _emulate_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_emulate STATIC ${_emulate_sources})
# ROS 1's generated messages do not build as C++20 (std::allocator<void>::rebind).
set_source_files_properties(mtm_emulator_ros.cpp PROPERTIES
  COMPILE_OPTIONS "-std=c++17" SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(vfix_emulate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
# vfix_devio, vfix_sim: by the layer table (engine/layers.cmake).
target_link_libraries(vfix_emulate PUBLIC vfix_sdk Threads::Threads)
if(TARGET vfix_ros1)
  target_link_libraries(vfix_emulate PUBLIC vfix_ros1 vfix_ros1_init)
endif()
