// lvbrt: the command-line interface. One subcommand per file (cmd_*.cpp).

#include <CLI/CLI.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"lvbrt: ray tracing with LVB (light visibility bit) shadow-test culling"};
  app.set_version_flag("--version", [] { return lvbrt::cli::version_text(); });
  app.require_subcommand(1);
  app.fallthrough(false);
  lvbrt::cli::register_info(app);
  lvbrt::cli::register_render(app);
  lvbrt::cli::register_lvb(app);
  lvbrt::cli::register_classes(app);
  lvbrt::cli::register_bench(app);
  lvbrt::cli::register_sim_mem(app);
  lvbrt::cli::register_sim(app);
  return lvbrt::cli::run_main(app, argc, argv);
}
