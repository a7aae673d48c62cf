#pragma once
// LVB options shared by the subcommands that compute bits (lvb, render, bench lvb): --lvb-test,
// which boxes count as blockers. Only "conservative" (the default) is safe for rendering; the
// others are study modes for reading the paper's "included in the frustum" (docs/lvb.md,
// "How the paper's test must be read"), labelled unsafe in --help, in the text and in the JSON.

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "lvbrt/lvb/lvb_builder.h"

namespace lvbrt::cli {

/// The blocker test every command uses by default: the only one safe for rendering.
inline constexpr const char* kDefaultLvbTest = "conservative";

/// Adds --lvb-test to `cmd` (a subcommand or an option group), writing into `value`.
void add_lvb_test_option(CLI::App& cmd, std::string& value);

/// The members "lvb_test" (the test's name) and "safe_for_rendering" for a JSON object.
void add_lvb_test_json(nlohmann::json& j, BlockerTest test);

/// "" for the conservative test; otherwise ", naive test (a study mode: NOT safe for
/// rendering)", to append to the text reports' description of the bits.
std::string lvb_test_note(BlockerTest test);

}  // namespace lvbrt::cli
