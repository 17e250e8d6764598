# The simulation models behind sim_master and sim_slave (and, later, the
# device emulators): a static library linked into each plugin. Position-
# independent because it ends up in shared objects; hidden so that two
# plugins loaded in one process do not export clashing copies.
file(GLOB _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_sim_models STATIC ${_sim_sources})
target_include_directories(vfix_sim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vfix_sim_models PUBLIC vfix_sdk)
set_target_properties(vfix_sim_models PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
