#pragma once
// kd-tree options shared by subcommands: --kd-preset and per-parameter overrides.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lvbrt/accel/kdtree_config.h"

namespace lvbrt::cli {

struct KdArgs {
  std::string preset = "default";
  std::optional<float> traversal_cost, intersection_cost, empty_bonus, depth_base;
  std::optional<int> max_depth, leaf_triangles, max_leaf_triangles, bad_refine_limit;
};

void add_kd_options(CLI::App& cmd, KdArgs& args);

/// The options add_kd_options adds, for refusing them where no kd-tree is built.
const std::vector<std::string>& kd_option_names();

/// The preset with the overrides applied; throws InputError for an unknown preset.
KdTreeConfig kd_config(const KdArgs& args);

}  // namespace lvbrt::cli
