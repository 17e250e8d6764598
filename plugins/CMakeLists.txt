add_subdirectory(fixtures)
add_subdirectory(behaviors)
add_subdirectory(devices)

# The bundled plugins wait for the layer check (engine/CMakeLists.txt), so
# that building one alone still refuses an include against the layers.
get_property(_vfix_plugins GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
foreach(_plugin IN LISTS _vfix_plugins)
  add_dependencies(${_plugin} vfix_layer_check)
endforeach()
