// `lvbrt sim-mem`: placeholder until the memory system lands (issue 6).

#include "cli_common.h"
#include "commands.h"

namespace lvbrt::cli {

void register_sim_mem(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("sim-mem", "Replay a memory trace through the simulated memory system (not yet built)");
  cmd->callback([] { throw UsageError("sim-mem: the memory system is not built yet"); });
}

}  // namespace lvbrt::cli
