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
target_link_libraries(vfix_emulate PUBLIC vfix_devio vfix_sim Threads::Threads)

# ROS 1 (Debian's roscpp, geometry_msgs, std_msgs), optional: the dvrk_mtm
# plugin's link 2 and `vfix emulate mtm --ros`. vfix_ros1 carries
# VFIX_HAVE_ROSCPP=1; without it both build and refuse ROS with the reason.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(VFIX_ROSCPP QUIET IMPORTED_TARGET GLOBAL roscpp)
endif()
if(VFIX_ROSCPP_FOUND)
  find_path(VFIX_GEOMETRY_MSGS_INCLUDE geometry_msgs/WrenchStamped.h)
  find_path(VFIX_STD_MSGS_INCLUDE std_msgs/Bool.h)
endif()
if(VFIX_ROSCPP_FOUND AND VFIX_GEOMETRY_MSGS_INCLUDE AND VFIX_STD_MSGS_INCLUDE)
  add_library(vfix_ros1 INTERFACE)
  target_link_libraries(vfix_ros1 INTERFACE PkgConfig::VFIX_ROSCPP)
  target_compile_definitions(vfix_ros1 INTERFACE VFIX_HAVE_ROSCPP=1)
  target_link_libraries(vfix_emulate PUBLIC vfix_ros1)
  message(STATUS "vfix: ROS 1 (roscpp ${VFIX_ROSCPP_VERSION}) found: dvrk_mtm link 2 and emulate mtm --ros")
else()
  message(STATUS "vfix: ROS 1 not found (libroscpp-dev, libgeometry-msgs-dev, libstd-msgs-dev): "
                 "dvrk_mtm builds without link 2")
endif()
