// `lvbrt render`: placeholder until the renderer lands (issue 4).

#include "cli_common.h"
#include "commands.h"

namespace lvbrt::cli {

void register_render(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("render", "Render a scene to PNG (not yet built)");
  cmd->callback([] { throw UsageError("render: the renderer is not built yet"); });
}

}  // namespace lvbrt::cli
