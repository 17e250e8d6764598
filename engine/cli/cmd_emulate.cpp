// vfix emulate mtm|slave [options]: dispatch to the device's emulator.
#include <cstdio>
#include <cstring>

#include "cli/commands.hpp"

namespace vfix::cli {

int cmd_emulate(int argc, char** argv) {
  const char* which = argc > 2 ? argv[2] : "";
  if (std::strcmp(which, "mtm") == 0) return cmd_emulate_mtm(argc - 1, argv + 1);
  if (std::strcmp(which, "slave") == 0) return cmd_emulate_slave(argc - 1, argv + 1);
  std::fprintf(stderr,
               "usage: vfix emulate mtm|slave [options]  (`vfix emulate mtm --help`)\n"
               "  mtm    a dVRK MTM behind its sawSocketStreamer (UDP JSON), servo_ci applied\n"
               "         by the osaCartesianImpedanceController law on a simulated arm\n"
               "  slave  a Simulink Real-Time Cartesian slave (UDP float64 packets) running\n"
               "         the simulator's stage on the deformed phantom\n");
  return 2;
}

}  // namespace vfix::cli
