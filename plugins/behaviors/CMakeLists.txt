# bundled behaviour plugins (the paper's TeleOp modes): one directory each,
# sharing vfix_behavior_common.
add_subdirectory(common)
foreach(_behavior position_following model_mediated force_bias palpation_overlay autonomous_scan)
  vfix_add_plugin(${_behavior} SOURCES ${_behavior}/${_behavior}.cpp
    LIBRARIES vfix_behavior_common)
  set_property(GLOBAL APPEND PROPERTY VFIX_BUNDLED_PLUGINS ${_behavior})
endforeach()
