#pragma once
// Pieces shared by the subcommands: the scene options every scene command takes, loading
// with warnings reported on stderr, --quiet, worker threads, refusing options that do nothing
// in the chosen mode, and run_main(), which gives every subcommand the same conventions
// (docs/DECISIONS.md, "Command line"): numeric options checked, -q/--quiet, `lvbrt help`,
// errors mapped to exit codes, SIGINT removing unfinished outputs (exit 130), and a failed
// write to standard output reported (exit 1). Outputs are declared with cli_outputs.h,
// progress shown with progress.h, JSON headed by build_info.h's json_document().

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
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

/// The LVB leaf box every command uses by default: tight boxes, since cells cull almost
/// nothing (docs/lvb.md, "Findings"; docs/DECISIONS.md).
inline constexpr const char* kDefaultLvbBounds = "tight";

/// Whether -q/--quiet was given: no progress output, and warnings reduced to one line.
bool quiet();

/// "1 light", "3 lights" (the plural adds an s).
std::string count_of(std::uint64_t n, std::string_view noun);

/// Options that select, load and adjust a scene.
struct SceneArgs {
  std::string scene;
  double time = 0;
  std::optional<int> detail;
  std::optional<int> tessellation;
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

/// One of --width/--height keeps the aspect ratio of `width` x `height` (rounded, at least 1);
/// both set both; neither leaves them. Throws UsageError when the derived edge passes
/// `max_edge`; `whose` names the ratio kept in the message ("the camera's").
void apply_image_size(const SceneArgs& args, const std::string& whose, int max_edge, int& width, int& height);

/// Loads, applies camera overrides (one of --width/--height keeps the camera's aspect ratio)
/// and prints warnings to stderr. Throws InputError/UsageError, also for scene options the
/// scene's format has no use for (--detail outside AFF, --tessellation on PLY/OBJ,
/// --texture-path on built-in and PLY scenes).
LoadedScene load(const SceneArgs& args);

/// Throws UsageError "OPTION: REASON" for the first of `options` given on `cmd`: for options
/// that would do nothing in the mode chosen (e.g. "--lvb-verify" without --lvb).
void refuse_if_given(const CLI::App& cmd, const std::vector<std::string>& options, const std::string& reason);

/// The threads a subcommand computes on: --threads N is honoured as given, also above the
/// core count (oversubscription is the user's choice); 0 means all cores. Run the work inside
/// run() so that every parallel loop of the library uses exactly these threads.
class WorkerThreads {
 public:
  explicit WorkerThreads(int requested);
  int count() const { return count_; }
  template <class F>
  void run(F&& work) {
    arena_.execute(std::forward<F>(work));
  }

 private:
  int count_;
  tbb::global_control limit_;
  tbb::task_arena arena_;
};

/// Runs the whole program: parses, dispatches, maps errors to exit codes (0 ok, 2 bad input
/// or usage, 1 internal failure or a failed write, 128 + signal when interrupted).
int run_main(CLI::App& app, int argc, char** argv);

}  // namespace lvbrt::cli
