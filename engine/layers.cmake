# The layers of engine/: the one table of which room may include which.
#
# Each row is "room : the rooms it stands on directly". A room may include
# its own headers, the SDK (vfix/...), and the headers of every room
# reachable from its row, the rooms below it; nothing else. Read by the
# layer check (cmake/VfixLayerCheck.cmake, run by every build: an include
# against this table fails the build with the file, line and edge) and by
# engine/CMakeLists.txt, which links each room's target to the targets of
# its row (PRIVATE). docs/architecture.md shows the graph generated from it.
#
# "(header)": the include is allowed but is not a link: core reads
# rtguard's C API (rtguard.h) and finds the interposer at run time (dlsym);
# the interposer itself is linked into executables only, never into libvfix.
#
# Why the edges that the design card does not draw (docs/architecture.md):
# - plugin on model: the host resolves a MODEL/CURVE parameter to a model
#   (vfix_host.find_model), so the loader knows the model room; model
#   itself names its models by core's rules (core/names.hpp), not plugin's.
# - register on explore and model: registration takes the exploration
#   data (contact clouds, point grids) and swaps updated models in.
# - scene on explore: the teleoperation tick feeds the exploration log,
#   and the scene plans a scan region's raster when it loads its models.
# - control, sim, devio stand apart on the SDK alone: they are PIC static
#   libraries with hidden symbols that bundled plugins link (a plugin may
#   not link libvfix), so they may not reach into libvfix's rooms; emulate,
#   the networked devices' far ends, sits on devio and sim for `vfix
#   emulate` and the tests.
# - regbench, the registration benchmark, stands apart for the same reason
#   the other way round: its truth is the simulator's deformation (sim), so
#   it is a static library on register and sim, not a room of libvfix (and
#   on study for its figures: study/raster.hpp's drawing and PNG writer).
# - plugin on guard: the host hands device plugins the guardian's slots
#   (vfix_host.guard); guard stands on nothing, so that the vfix-guardian
#   executable is its objects alone.
# - loop on core alone: the loop calls a TickHandler and knows nothing of
#   rendering; render on core alone (Algorithm 1 needs the ABI's element,
#   Eigen, and core's invariant checks, core/check.hpp).
set(VFIX_LAYERS
  "rtguard  :"
  "core     : rtguard(header)"
  "geometry : core"
  "model    : geometry"
  "guard    :"
  "plugin   : model guard"
  "render   : core"
  "explore  : geometry"
  "register : explore model"
  "record   : core"
  "study    : geometry record"
  "loop     : core"
  "control  :"
  "sim      : control"
  "devio    :"
  "emulate  : devio sim"
  "regbench : register sim study"
  "scene    : explore loop plugin render record"
  "bench    : scene"
  "conform  : plugin render"
  "dsl      : scene"
  "view     : scene"
  "cli      : bench conform dsl emulate record regbench register study view"
)

# Plugins (plugins/**, and the guide's examples in docs/examples/**) include
# the SDK and files of their own directory; a row adds what they link: the
# stand-apart rooms above (and what those stand on), or a shared plugin
# directory. "*" matches one directory level. Plugins with no row: the SDK
# alone. Nothing in engine/ includes a plugin.
set(VFIX_PLUGIN_LAYERS
  "plugins/behaviors/*             : plugins/behaviors/common"
  "plugins/devices/sim_master      : sim"
  "plugins/devices/sim_slave       : sim"
  "plugins/devices/cartesian_slave : devio"
  "plugins/devices/dvrk_mtm        : devio"
)
