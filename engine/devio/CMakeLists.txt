# Device I/O: the links and wire formats of the networked devices (UDP with
# peer filtering and counters, the sawSocketStreamer's JSON, the Cartesian
# slave's packets, the dVRK's impedance law). A static library on the public
# SDK alone, so that the device plugins (which may not link libvfix), their
# emulators (vfix emulate) and the tests all run the same code. PIC and
# hidden, as vfix_sim is, for the same reasons.
file(GLOB _devio_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _devio_sources EXCLUDE REGEX "/ros1_[^/]*\\.cpp$")
add_library(vfix_devio STATIC ${_devio_sources})
target_include_directories(vfix_devio PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
# zlib: the slave packet's CRC-32 (a static library's private dependency
# still reaches whoever links it: the plugins, the emulators, the tests).
target_link_libraries(vfix_devio PUBLIC vfix_sdk PRIVATE ZLIB::ZLIB)
set_target_properties(vfix_devio PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# ROS 1 (Debian's roscpp, geometry_msgs, std_msgs, sensor_msgs), optional:
# the dvrk_mtm plugin's link 2 (force stream, enable and home, pedals) and
# `vfix emulate mtm --ros`. crtk_msgs is not packaged: ros1_crtk_msgs.hpp
# carries its two types. vfix_ros1 carries
# VFIX_HAVE_ROSCPP=1; without it both build and refuse ROS with the reason.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(VFIX_ROSCPP QUIET IMPORTED_TARGET GLOBAL roscpp)
endif()
if(VFIX_ROSCPP_FOUND)
  find_path(VFIX_GEOMETRY_MSGS_INCLUDE geometry_msgs/WrenchStamped.h)
  find_path(VFIX_STD_MSGS_INCLUDE std_msgs/Bool.h)
  find_path(VFIX_SENSOR_MSGS_INCLUDE sensor_msgs/Joy.h)
endif()
if(VFIX_ROSCPP_FOUND AND VFIX_GEOMETRY_MSGS_INCLUDE AND VFIX_STD_MSGS_INCLUDE AND VFIX_SENSOR_MSGS_INCLUDE)
  add_library(vfix_ros1 INTERFACE)
  target_link_libraries(vfix_ros1 INTERFACE PkgConfig::VFIX_ROSCPP)
  target_compile_definitions(vfix_ros1 INTERFACE VFIX_HAVE_ROSCPP=1)
  # The once-per-process ros::init both users share (C++17: ROS 1's headers
  # are not C++20).
  add_library(vfix_ros1_init STATIC ${CMAKE_CURRENT_SOURCE_DIR}/ros1_init.cpp)
  target_include_directories(vfix_ros1_init PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
  target_link_libraries(vfix_ros1_init PUBLIC vfix_ros1)
  set_target_properties(vfix_ros1_init PROPERTIES CXX_STANDARD 17 UNITY_BUILD OFF
    POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  message(STATUS "vfix: ROS 1 (roscpp ${VFIX_ROSCPP_VERSION}) found: dvrk_mtm link 2 and emulate mtm --ros")
else()
  message(STATUS "vfix: ROS 1 not found (libroscpp-dev, libgeometry-msgs-dev, libstd-msgs-dev, "
                 "libsensor-msgs-dev): "
                 "dvrk_mtm builds without link 2")
endif()
