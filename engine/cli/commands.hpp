// The `vfix` subcommands. Each returns the process exit code:
// 0 success, 1 the work failed (a check or a run), 2 bad usage;
// 3 (vfix register) registered, but the result is not trustworthy
// (register/quality.hpp's verdict; --out is then withheld).
#pragma once

namespace vfix::cli {

int cmd_run(int argc, char** argv);
int cmd_check(int argc, char** argv);
int cmd_plugins(int argc, char** argv);
int cmd_mesh(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_conform(int argc, char** argv);
int cmd_explore(int argc, char** argv);
int cmd_register(int argc, char** argv);
// vfix plot BAG --out FILE.png (cmd_plot.cpp).
int cmd_plot(int argc, char** argv);
// vfix view BAG: a recording replayed in the view's page (cmd_view.cpp).
int cmd_view(int argc, char** argv);
// vfix emulate mtm|slave: cmd_emulate dispatches on argv[2].
int cmd_emulate(int argc, char** argv);
int cmd_emulate_mtm(int argc, char** argv);
int cmd_emulate_slave(int argc, char** argv);
// vfix study analyse DIR (argv[2] == "analyse").
int cmd_study_analyse(int argc, char** argv);
// vfix study run|trial: a study's trials (cmd_study.cpp).
int cmd_study(int argc, char** argv);

}  // namespace vfix::cli
