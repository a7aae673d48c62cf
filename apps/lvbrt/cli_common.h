#pragma once
// Pieces shared by the subcommands: the scene options every command takes, value parsing
// with errors that name the option, and loading with warnings reported on stderr.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/load_options.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt::cli {

/// Raised for invalid option values found after CLI11's own parsing; exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Options that select, load and adjust a scene.
struct SceneArgs {
  std::string scene;
  double time = 0;
  int detail = 0;
  int tessellation = 0;  // 0: library default
  std::vector<std::string> texture_paths;
  std::vector<std::string> lights;  // "x,y,z[,r,g,b]"
  std::string from, at, up;         // "x,y,z"
  std::optional<double> fov;
  std::optional<int> width, height;
};

/// Adds SCENE and the scene options to a subcommand.
void add_scene_options(CLI::App& cmd, SceneArgs& args);

/// A scene loaded and snapshotted as the options say.
struct LoadedScene {
  SceneDescription description;
  Scene scene;
  double snapshot_seconds = 0;
  Diagnostics diagnostics;
};

/// Loads, applies camera overrides and prints warnings to stderr. Throws InputError/UsageError.
LoadedScene load(const SceneArgs& args);

/// The machine's physical memory in bytes (0 when unknown): work whose estimate passes it is
/// refused before it allocates.
std::uint64_t host_memory_bytes();

/// Runs the whole program: parses, dispatches, maps errors to exit codes (0 ok, 2 bad input
/// or usage, 1 internal failure).
int run_main(CLI::App& app, int argc, char** argv);

}  // namespace lvbrt::cli
