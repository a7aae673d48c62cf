#pragma once
// Locating the shared benchmark scenes from tests: $LVBRT_SCENES, default ../shared/scenes
// relative to the project root. Missing scenes skip the test with a visible message, except
// under CI=true, where they fail it (CI must never silently skip).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace lvbrt::testing {

inline std::filesystem::path scenes_root() {
  if (const char* env = std::getenv("LVBRT_SCENES"); env && *env) return env;
  return std::filesystem::path(LVBRT_SOURCE_DIR) / ".." / "shared" / "scenes";
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

/// Path of a test input committed under tests/data.
inline std::filesystem::path test_data(const std::string& relative) {
  return std::filesystem::path(LVBRT_SOURCE_DIR) / "tests" / "data" / relative;
}

}  // namespace lvbrt::testing

/// Declares `var` as the path of a shared scene file, skipping (or failing under CI) if absent.
#define LVBRT_REQUIRE_SCENE(var, relative)                                                   \
  const std::filesystem::path var = ::lvbrt::testing::scenes_root() / (relative);            \
  if (!std::filesystem::exists(var)) {                                                       \
    if (::lvbrt::testing::running_in_ci()) {                                                 \
      FAIL() << "shared scene missing under CI: " << var << " (set LVBRT_SCENES)";           \
    } else {                                                                                 \
      GTEST_SKIP() << "shared scene not found: " << var                                      \
                   << " (set LVBRT_SCENES to the folder holding bart/ and stanford-bunny/)"; \
    }                                                                                        \
  }
