// vfix emulate slave: being built (issue 8); the emulator lands with its device plugin.
#include <cstdio>

#include "cli/commands.hpp"

namespace vfix::cli {

int cmd_emulate_slave(int, char**) {
  std::fprintf(stderr, "vfix emulate slave: not in this build yet\n");
  return 2;
}

}  // namespace vfix::cli
