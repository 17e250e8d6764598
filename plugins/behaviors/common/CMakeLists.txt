# What the bundled behaviours share (contact normal, the master-slave map,
# the raster pattern): a static library on the SDK alone, linked into each
# behaviour plugin; PIC because it ends up in shared objects, hidden so that
# two plugins in one process do not export clashing copies.
file(GLOB _common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_behavior_common STATIC ${_common_sources})
target_include_directories(vfix_behavior_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vfix_behavior_common PUBLIC vfix_sdk)
set_target_properties(vfix_behavior_common PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
