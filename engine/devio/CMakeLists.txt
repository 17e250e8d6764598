# Device I/O: the links and wire formats of the networked devices (UDP with
# peer filtering and counters, the sawSocketStreamer's JSON, the Cartesian
# slave's packets, the dVRK's impedance law). A static library on the public
# SDK alone, so that the device plugins (which may not link libvfix), their
# emulators (vfix emulate) and the tests all run the same code. PIC and
# hidden, as vfix_sim is, for the same reasons.
file(GLOB _devio_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_devio STATIC ${_devio_sources})
target_include_directories(vfix_devio PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(vfix_devio PUBLIC vfix_sdk)
set_target_properties(vfix_devio PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
