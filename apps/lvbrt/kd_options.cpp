#include "kd_options.h"

namespace lvbrt::cli {

void add_kd_options(CLI::App& cmd, KdArgs& args) {
  auto* group = cmd.add_option_group("kd-tree", "kd-tree build parameters (docs/ARCHITECTURE.md)");
  std::string names;
  for (const std::string& n : kdtree_preset_names()) names += (names.empty() ? "" : ", ") + n;
  group->add_option("--kd-preset", args.preset, "Parameter preset: " + names)->capture_default_str();
  group->add_option("--kd-traversal-cost", args.traversal_cost, "SAH cost of a traversal step")->check(CLI::PositiveNumber);
  group->add_option("--kd-intersection-cost", args.intersection_cost, "SAH cost of a triangle test")->check(CLI::PositiveNumber);
  group->add_option("--kd-empty-bonus", args.empty_bonus, "SAH bonus for cutting off empty space (0..1)")->check(CLI::Range(0.0, 1.0));
  group->add_option("--kd-max-depth", args.max_depth, "Maximum depth (0: depth base + 1.3 log2 N)")->check(CLI::Range(0, 60));
  group->add_option("--kd-depth-base", args.depth_base, "Constant of the depth rule (pbrt: 8; preset default: 0)")->check(CLI::Range(-20.0, 40.0));
  group->add_option("--kd-leaf-triangles", args.leaf_triangles, "Nodes with at most this many triangles become leaves")->check(CLI::Range(0, 1 << 20));
  group->add_option("--kd-max-leaf-triangles", args.max_leaf_triangles, "Split leaves larger than this")->check(CLI::Range(1, 1 << 20));
  group->add_option("--kd-bad-refines", args.bad_refine_limit, "Tolerated non-improving splits per path")->check(CLI::Range(0, 64));
}

const std::vector<std::string>& kd_option_names() {
  static const std::vector<std::string> names{"--kd-preset",         "--kd-traversal-cost", "--kd-intersection-cost",
                                              "--kd-empty-bonus",    "--kd-max-depth",      "--kd-depth-base",
                                              "--kd-leaf-triangles", "--kd-max-leaf-triangles", "--kd-bad-refines"};
  return names;
}

KdTreeConfig kd_config(const KdArgs& args) {
  KdTreeConfig c = kdtree_preset(args.preset);
  if (args.traversal_cost) c.traversal_cost = *args.traversal_cost;
  if (args.intersection_cost) c.intersection_cost = *args.intersection_cost;
  if (args.empty_bonus) c.empty_bonus = *args.empty_bonus;
  if (args.max_depth) c.max_depth = *args.max_depth;
  if (args.depth_base) c.depth_base = *args.depth_base;
  if (args.leaf_triangles) c.leaf_triangles = *args.leaf_triangles;
  if (args.max_leaf_triangles) c.max_leaf_triangles = *args.max_leaf_triangles;
  if (args.bad_refine_limit) c.bad_refine_limit = *args.bad_refine_limit;
  return c;
}

}  // namespace lvbrt::cli
