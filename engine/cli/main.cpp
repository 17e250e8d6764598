// vfix: the command. One subcommand per file (cmd_*.cpp).
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/commands.hpp"
#include "core/version.hpp"

namespace {

void print_help() {
  std::printf(
      "vfix %s: haptic rendering engine for model-mediated telemanipulation\n"
      "\n"
      "usage: vfix <command> [options]\n"
      "\n"
      "commands:\n"
      "  run       run a scene (a script, or flags): devices, fixtures, modes, rules and the\n"
      "            haptic loop, then print the rate report; --watch reloads a changed script\n"
      "  check     compile a script (SCRIPT.vfx) and build its scene as run would, short of\n"
      "            opening the devices; summarise the scene, or show its errors\n"
      "  plugins   list the plugins found on the plugin path, with their parameters;\n"
      "            plugins NAME...: only those\n"
      "  mesh      mesh info FILE: load a mesh (STL, OBJ, PLY, OFF) and report or refuse it\n"
      "  bench     measure the haptic loop: latency, jitter, free-running rate per mesh size\n"
      "            (bench registration: registration on partial scans against the truth)\n"
      "  conform   run the conformance suite on plugin files (PLUGIN.so...)\n"
      "  explore   explore info|export|calibrate BAG: a bag's summary, CSV, probe calibration\n"
      "  register  register a moving point set or mesh onto a fixed one (coherent point\n"
      "            drift: rigid, affine, nonrigid); report the fit, --out the moved set\n"
      "  plot      plot BAG --out FILE.png: a recorded session (run --record): force and\n"
      "            distance over time, the traced path against the target curve\n"
      "  view      view BAG: replay a recorded session (run --record) in the live view's\n"
      "            page, with a timeline to scrub (docs/view.md)\n"
      "  emulate   emulate mtm|slave: the far end of a networked device on loopback (the\n"
      "            dVRK's sawSocketStreamer and arm, the Simulink Cartesian slave)\n"
      "  study     study run STUDY.vfx: a study's trials, each in its own process, recorded\n"
      "            to a directory; study analyse DIR: the paper's metrics, both tests, CIs\n"
      "            and figures of a study directory's trials (docs/study.md)\n"
      "  version   print the version\n"
      "\n"
      "`vfix <command> --help` describes a command's options.\n",
      vfix::version());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "-h") == 0) {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "run") return vfix::cli::cmd_run(argc, argv);
  if (cmd == "check") return vfix::cli::cmd_check(argc, argv);
  if (cmd == "plugins") return vfix::cli::cmd_plugins(argc, argv);
  if (cmd == "mesh") return vfix::cli::cmd_mesh(argc, argv);
  if (cmd == "bench") return vfix::cli::cmd_bench(argc, argv);
  if (cmd == "conform") return vfix::cli::cmd_conform(argc, argv);
  if (cmd == "explore") return vfix::cli::cmd_explore(argc, argv);
  if (cmd == "register") return vfix::cli::cmd_register(argc, argv);
  if (cmd == "plot") return vfix::cli::cmd_plot(argc, argv);
  if (cmd == "view") return vfix::cli::cmd_view(argc, argv);
  if (cmd == "emulate") return vfix::cli::cmd_emulate(argc, argv);
  if (cmd == "study") return vfix::cli::cmd_study(argc, argv);
  if (cmd == "version" || cmd == "--version") {
    std::printf("vfix %s\n", vfix::version());
    return 0;
  }
  std::fprintf(stderr, "vfix: unknown command '%s'; try `vfix help`\n", cmd.c_str());
  return 2;
}
