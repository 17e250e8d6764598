# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(geometry ${_room_sources})
# Embree (closest-point scenes) and CGAL (AABB tree, mesh repair), both
# behind this room's .cpp files: no header of geometry/ includes them, so no
# other room compiles against them.
target_link_libraries(vfix_geometry PRIVATE embree CGAL::CGAL)
# Unity builds (CMAKE_UNITY_BUILD, the presets' default) merge a room's
# sources into a few translation units; these define helpers of the same
# name in their anonymous namespaces, or give a class a member of an
# anonymous-namespace type (-Wsubobject-linkage), so they compile alone.
set_source_files_properties(shape_generators.cpp cgal_aabb_closest.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
