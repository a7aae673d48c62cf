#pragma once

#include <CLI/CLI.hpp>

namespace lvbrt::cli {

/// `lvbrt info SCENE`: what a scene holds.
void register_info(CLI::App& app);

}  // namespace lvbrt::cli
