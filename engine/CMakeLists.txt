# The public SDK: what a plugin author includes, and nothing else.
add_library(vfix_sdk INTERFACE)
add_library(vfix::sdk ALIAS vfix_sdk)
target_include_directories(vfix_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vfix_sdk INTERFACE Eigen3::Eigen)
target_compile_features(vfix_sdk INTERFACE cxx_std_20)
set_target_properties(vfix_sdk PROPERTIES EXPORT_NAME sdk)

# The rooms. Each room is a target of its own, vfix_<room>, linked PRIVATE to
# the targets of the rooms its row of the layer table (layers.cmake) names;
# the links are made below, from the table, once every room has its target.
# The rooms of libvfix are OBJECT libraries (vfix_engine_room); control,
# sim, devio and emulate are static libraries that plugins link too, rtguard
# and cli static libraries for executables. Engine sources include each
# other as "room/file.hpp" from this directory, so every room has it as an
# include directory: the layer check, not the include path, keeps the rooms
# apart.
include(${PROJECT_SOURCE_DIR}/cmake/VfixLayers.cmake)
vfix_layers_load(${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)

# vfix_engine_room(<room> <sources...>): a room of libvfix, an OBJECT library
# whose objects libvfix links. Its include directory and the SDK are its
# interface; what it takes from packages (CGAL, Embree, NLopt, dl) its own
# CMakeLists adds PRIVATE, so no other room compiles against them.
function(vfix_engine_room room)
  add_library(vfix_${room} OBJECT ${ARGN})
  target_include_directories(vfix_${room} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine>)
  target_link_libraries(vfix_${room} PUBLIC vfix_sdk)
  # libvfix's symbols keep the default visibility: the tests and the vfix
  # command link the rooms' code through it.
endfunction()

# libvfix: the one shared library that the vfix command, the tests and the
# installed package link, made of the rooms' objects.
add_library(vfix_engine SHARED)
add_library(vfix::engine ALIAS vfix_engine)
set_target_properties(vfix_engine PROPERTIES OUTPUT_NAME vfix
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} LINKER_LANGUAGE CXX)
# The engine's internal headers are not installed: the SDK is the contract.
# In the build tree the white-box tests and the vfix command include them.
target_include_directories(vfix_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
set_target_properties(vfix_engine PROPERTIES EXPORT_NAME engine)
target_link_libraries(vfix_engine PUBLIC vfix_sdk Threads::Threads)

add_subdirectory(rtguard)
add_subdirectory(core)
add_subdirectory(guard)
add_subdirectory(plugin)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(devio)
add_subdirectory(emulate)
add_subdirectory(model)
add_subdirectory(explore)
add_subdirectory(register)
add_subdirectory(record)
add_subdirectory(study)
add_subdirectory(regbench)
add_subdirectory(bench)
add_subdirectory(loop)
add_subdirectory(scene)
add_subdirectory(dsl)
add_subdirectory(conform)
add_subdirectory(view)
add_subdirectory(cli)

# The rooms' links, from the table. A room of libvfix that stands on another
# takes its usage requirements (the objects all go into libvfix); a room
# outside libvfix that stands on one of its rooms links libvfix itself; a
# "(header)" room is not linked (rtguard's interposer belongs to executables).
file(GLOB _room_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _room_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_dir} AND NOT _dir STREQUAL "include"
     AND NOT _dir IN_LIST VFIX_LAYER_ROOMS)
    message(FATAL_ERROR "engine/${_dir}: a room without a row in engine/layers.cmake")
  endif()
endforeach()
foreach(_room IN LISTS VFIX_LAYER_ROOMS)
  if(NOT TARGET vfix_${_room})
    message(FATAL_ERROR "engine/layers.cmake: room '${_room}' has no target vfix_${_room}")
  endif()
  get_target_property(_type vfix_${_room} TYPE)
  if(_type STREQUAL "OBJECT_LIBRARY")
    target_link_libraries(vfix_engine PRIVATE vfix_${_room})
  endif()
  set(_links "")
  foreach(_dep IN LISTS VFIX_LAYER_LINKS_${_room})
    get_target_property(_dep_type vfix_${_dep} TYPE)
    if(_dep_type STREQUAL "OBJECT_LIBRARY" AND NOT _type STREQUAL "OBJECT_LIBRARY")
      list(APPEND _links vfix_engine)
    else()
      list(APPEND _links vfix_${_dep})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES _links)
  if(_links)
    target_link_libraries(vfix_${_room} PRIVATE ${_links})
  endif()
endforeach()

# The layer check: every include of engine/, plugins/ and docs/examples/
# against the table, on every build that changed a source or the table. A
# violation fails the build with the file, line, include and edge
# (cmake/VfixLayerCheck.cmake); the rooms wait for it, so nothing of
# libvfix builds on an include the table refuses.
file(GLOB_RECURSE _layer_inputs CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/engine/*.h ${PROJECT_SOURCE_DIR}/engine/*.hpp
  ${PROJECT_SOURCE_DIR}/engine/*.c ${PROJECT_SOURCE_DIR}/engine/*.cc
  ${PROJECT_SOURCE_DIR}/engine/*.cpp ${PROJECT_SOURCE_DIR}/engine/*.cxx
  ${PROJECT_SOURCE_DIR}/plugins/*.h ${PROJECT_SOURCE_DIR}/plugins/*.hpp
  ${PROJECT_SOURCE_DIR}/plugins/*.c ${PROJECT_SOURCE_DIR}/plugins/*.cc
  ${PROJECT_SOURCE_DIR}/plugins/*.cpp ${PROJECT_SOURCE_DIR}/plugins/*.cxx
  ${PROJECT_SOURCE_DIR}/docs/examples/*.h ${PROJECT_SOURCE_DIR}/docs/examples/*.hpp
  ${PROJECT_SOURCE_DIR}/docs/examples/*.cpp)
set(_layer_stamp ${CMAKE_CURRENT_BINARY_DIR}/layer_check.stamp)
add_custom_command(OUTPUT ${_layer_stamp}
  COMMAND ${CMAKE_COMMAND} -DVFIX_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DVFIX_LAYER_STAMP=${_layer_stamp} -P ${PROJECT_SOURCE_DIR}/cmake/VfixLayerCheck.cmake
  DEPENDS ${_layer_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake
          ${PROJECT_SOURCE_DIR}/cmake/VfixLayers.cmake ${PROJECT_SOURCE_DIR}/cmake/VfixLayerCheck.cmake
  COMMENT "Checking the includes of engine/ and plugins/ against engine/layers.cmake"
  VERBATIM)
add_custom_target(vfix_layer_check ALL DEPENDS ${_layer_stamp})
foreach(_room IN LISTS VFIX_LAYER_ROOMS)
  add_dependencies(vfix_${_room} vfix_layer_check)
endforeach()
add_dependencies(vfix_engine vfix_layer_check)
