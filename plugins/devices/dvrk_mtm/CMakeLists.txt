# Link 2 (ROS 1) only when roscpp was found (engine/emulate/CMakeLists.txt
# defines vfix_ros1); without it force_link "ros" is refused with the reason.
# ros_link.cpp is C++17: ROS 1's generated messages do not build as C++20.
add_library(dvrk_mtm_ros OBJECT ros_link.cpp)
set_target_properties(dvrk_mtm_ros PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON UNITY_BUILD OFF)
target_link_libraries(dvrk_mtm_ros PRIVATE Threads::Threads)
# The VFIX_BUTTON_* bits (a C header, fine as C++17).
target_include_directories(dvrk_mtm_ros PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
vfix_add_plugin(dvrk_mtm SOURCES dvrk_mtm.cpp dvrk_mtm_check.cpp streamer_link.cpp
  LIBRARIES vfix_devio dvrk_mtm_ros Threads::Threads)
if(TARGET vfix_ros1)
  target_link_libraries(dvrk_mtm_ros PRIVATE vfix_ros1 vfix_ros1_init)
  target_link_libraries(dvrk_mtm PRIVATE vfix_ros1)
  # roscpp's threads outlive any one instance: never unmap its code under them.
  target_link_options(dvrk_mtm PRIVATE -Wl,-z,nodelete)
endif()
set_property(GLOBAL APPEND PROPERTY VFIX_BUNDLED_PLUGINS dvrk_mtm)
