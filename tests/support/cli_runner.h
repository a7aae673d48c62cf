#pragma once
// Running the `lvbrt` executable from tests: CTest passes its path in $LVBRT_CLI.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_scenes.h"

namespace lvbrt::testing {

struct CliRun {
  int status = -1;  ///< exit status, -1 if killed by a signal
  std::string out, err;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `p` in single quotes, for the shell syntax run_lvbrt and run_shell take (test paths hold no
/// quotes).
inline std::string quoted_path(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// Runs `$LVBRT_CLI args` (args in shell syntax) with stdin from /dev/null.
inline CliRun run_lvbrt(const std::string& args) {
  const char* cli = std::getenv("LVBRT_CLI");
  if (!cli) return {};
  const std::string base = ::testing::TempDir() + "lvbrt_cli_" + std::to_string(::getpid());
  const std::string cmd = std::string(cli) + " " + args + " >" + base + ".out 2>" + base + ".err </dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(base + ".out"), read_text(base + ".err")};
}

/// Runs a shell script in which "$LVBRT" is the CLI, for redirections, limits and environment
/// (e.g. `ulimit -f 16; "$LVBRT" render ...`, `"$LVBRT" info X >/dev/full`); the script's own
/// stdout and stderr are captured.
inline CliRun run_shell(const std::string& script) {
  const char* cli = std::getenv("LVBRT_CLI");
  if (!cli) return {};
  const std::string base = ::testing::TempDir() + "lvbrt_sh_" + std::to_string(::getpid());
  {
    std::ofstream(base + ".sh") << "LVBRT='" << cli << "'\n" << script << "\n";
  }
  const std::string cmd = "sh " + base + ".sh >" + base + ".out 2>" + base + ".err </dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(base + ".out"), read_text(base + ".err")};
}

/// A fresh, empty folder for one test's files.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("lvbrt_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The names in a folder, sorted (hidden temporary files included).
inline std::vector<std::string> folder_names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace lvbrt::testing

/// Skips a test when the CLI's path is unknown (not run through CTest); fails under CI=true.
#define LVBRT_REQUIRE_CLI()                                                              \
  if (!std::getenv("LVBRT_CLI")) {                                                       \
    if (::lvbrt::testing::running_in_ci()) FAIL() << "LVBRT_CLI not set under CI";       \
    GTEST_SKIP() << "LVBRT_CLI not set (run the test through ctest)";                    \
  }
