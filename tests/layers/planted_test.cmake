# The layer check against a small planted tree (cmake -P; tests/layers):
# 1. a tree that keeps the layers passes;
# 2. the same tree with planted violations fails, and says for each one the
#    file, the line, the include and the forbidden edge, and nothing else;
# 3. a layer table with a cycle is refused with the rooms that make it.
#   cmake -DVFIX_SOURCE_DIR=<source> -DWORK_DIR=<scratch> -P planted_test.cmake

set(checker ${VFIX_SOURCE_DIR}/cmake/VfixLayerCheck.cmake)
set(table ${VFIX_SOURCE_DIR}/engine/layers.cmake)
set(tree ${WORK_DIR}/planted)
file(REMOVE_RECURSE ${tree})

function(plant rel text)
  file(WRITE ${tree}/${rel} "${text}")
endfunction()

function(run_check out_rc out_text)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -DVFIX_SOURCE_DIR=${tree} -DVFIX_LAYER_TABLE=${ARGN}
            -P ${checker}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${out}${err}" PARENT_SCOPE)
endfunction()

# 1. A tree within the layers: rooms on what is below them (directly and
# through another room), the SDK everywhere, relative and local includes,
# system headers, a plugin on the room it links and on its kind's common/.
plant(engine/include/vfix/abi.h "#pragma once\n#include <stdint.h>\n")
plant(engine/include/vfix/sdk.hpp "#pragma once\n#include \"vfix/abi.h\"\n#include <vector>\n")
plant(engine/core/clock.hpp "#pragma once\n")
plant(engine/core/clock.cpp "#include \"core/clock.hpp\"\n#include \"rtguard/rtguard.h\"\n")
plant(engine/rtguard/rtguard.h "#pragma once\n")
plant(engine/geometry/mesh.hpp "#pragma once\n#include \"core/clock.hpp\"\n#include <Eigen/Core>\n")
plant(engine/geometry/detail/part.hpp "#pragma once\n")
plant(engine/geometry/mesh.cpp "#include \"geometry/mesh.hpp\"\n#include \"detail/part.hpp\"\n  #  include <vfix/abi.h>\n")
plant(engine/model/model_library.cpp
  "#include \"model/model_library.hpp\"\n\n#include \"core/clock.hpp\"\n#include \"geometry/mesh.hpp\"\n")
plant(engine/model/model_library.hpp "#pragma once\n")
plant(engine/plugin/names.hpp "#pragma once\n")
plant(engine/explore/scan_plan.hpp "#pragma once\n")
plant(engine/scene/scene.cpp "#include \"plugin/names.hpp\"\n#include \"core/clock.hpp\"\n")
plant(engine/sim/device_io.hpp "#pragma once\n")
plant(engine/devio/udp_link.hpp "#pragma once\n")
plant(engine/control/law.hpp "#pragma once\n")
plant(plugins/behaviors/common/raster.hpp "#pragma once\n#include <vfix/sdk.hpp>\n")
plant(plugins/behaviors/scan/scan.cpp "#include \"common/raster.hpp\"\n#include <vfix/sdk.hpp>\n")
plant(plugins/devices/sim_slave/sim_slave.cpp
  "#include \"sim/device_io.hpp\"\n#include \"control/law.hpp\"\n#include \"local.hpp\"\n")
plant(plugins/devices/sim_slave/local.hpp "#pragma once\n")
plant(plugins/devices/cartesian_slave/cartesian_slave.cpp
  "#include \"devio/udp_link.hpp\"\n#include <vfix/sdk.hpp>\n")

run_check(rc text ${table})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the layer check refused a tree within the layers:\n${text}")
endif()

# 2. The violations, planted.
plant(engine/model/model_library.cpp
  "#include \"model/model_library.hpp\"\n\n#include \"explore/scan_plan.hpp\"\n\n#include \"core/clock.hpp\"\n#include \"geometry/mesh.hpp\"\n#include \"plugin/names.hpp\"\n// #include \"plugin/names.hpp\" (a comment: not an include)\n#include \"plugin/names.hpp\"\n")
plant(engine/geometry/mesh.cpp "#include \"geometry/mesh.hpp\"\n#include \"detail/part.hpp\"\n#include \"../plugin/names.hpp\"\n")
plant(engine/core/uses_plugin.cpp "#include \"core/clock.hpp\"\n#include \"common/raster.hpp\"\n")
plant(engine/include/vfix/sdk.hpp "#pragma once\n#include \"vfix/abi.h\"\n#include \"core/clock.hpp\"\n")
plant(engine/newroom/thing.cpp "#include \"core/clock.hpp\"\n")
plant(plugins/devices/cartesian_slave/cartesian_slave.cpp
  "#include \"devio/udp_link.hpp\"\n#include \"sim/device_io.hpp\"\n#include <vfix/sdk.hpp>\n")
plant(plugins/behaviors/scan/scan.cpp "#include \"common/raster.hpp\"\n#include <core/clock.hpp>\n")
plant(plugins/fixtures/wall/wall.cpp "#include <vfix/sdk.hpp>\n\n#include \"geometry/mesh.hpp\"\n")

run_check(rc text ${table})
if(rc EQUAL 0)
  message(FATAL_ERROR "the layer check passed a tree with planted violations:\n${text}")
endif()
set(expected
  "engine/core/uses_plugin.cpp:2: includes \"common/raster.hpp\": room 'core' may not depend on plugin 'plugins/behaviors/common' (nothing in engine/ includes a plugin)"
  "engine/geometry/mesh.cpp:3: includes \"../plugin/names.hpp\": room 'geometry' may not depend on 'plugin' (allowed: core)"
  "engine/include/vfix/sdk.hpp:3: includes \"core/clock.hpp\": the SDK (engine/include/vfix) may not depend on 'core': it is installed alone and includes only itself"
  "engine/model/model_library.cpp:3: includes \"explore/scan_plan.hpp\": room 'model' may not depend on 'explore' (allowed: core, geometry)"
  "engine/model/model_library.cpp:7: includes \"plugin/names.hpp\": room 'model' may not depend on 'plugin' (allowed: core, geometry)"
  "engine/model/model_library.cpp:9: includes \"plugin/names.hpp\": room 'model' may not depend on 'plugin' (allowed: core, geometry)"
  "engine/newroom/thing.cpp:1: room 'newroom' is not in the layer table"
  "plugins/behaviors/scan/scan.cpp:2: includes <core/clock.hpp>: plugin 'plugins/behaviors/scan' may not depend on 'core' (allowed: the SDK, plugins/behaviors/common)"
  "plugins/devices/cartesian_slave/cartesian_slave.cpp:2: includes \"sim/device_io.hpp\": plugin 'plugins/devices/cartesian_slave' may not depend on 'sim' (allowed: the SDK, devio)"
  "plugins/fixtures/wall/wall.cpp:3: includes \"geometry/mesh.hpp\": plugin 'plugins/fixtures/wall' may not depend on 'geometry' (allowed: the SDK)"
)
set(missing "")
foreach(line IN LISTS expected)
  string(FIND "${text}" "${line}" at)
  if(at EQUAL -1)
    string(APPEND missing "  ${line}\n")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "the layer check did not report:\n${missing}It said:\n${text}")
endif()
# Nothing else: one report per planted violation, and the count.
string(REGEX MATCHALL "(^|\n)(engine|plugins)/[^\n]*:[0-9]+: " reports "${text}")
list(LENGTH reports n_reports)
list(LENGTH expected n_expected)
if(NOT n_reports EQUAL n_expected)
  message(FATAL_ERROR "the layer check made ${n_reports} reports, expected ${n_expected}:\n${text}")
endif()
if(NOT text MATCHES "vfix layers: ${n_expected} include\\(s\\) against the layer table")
  message(FATAL_ERROR "the layer check did not sum up the ${n_expected} violations:\n${text}")
endif()

# 3. A table with a cycle.
file(WRITE ${WORK_DIR}/cyclic_layers.cmake
  "set(VFIX_LAYERS \"core : model\" \"geometry : core\" \"model : geometry\")\n")
run_check(rc text ${WORK_DIR}/cyclic_layers.cmake)
if(rc EQUAL 0 OR NOT text MATCHES "the rows make a cycle through '(core|geometry|model)'")
  message(FATAL_ERROR "the layer check took a table with a cycle (rc ${rc}):\n${text}")
endif()

message(STATUS "layer check: the clean tree passed, ${n_expected} planted violations reported, the cycle refused")
