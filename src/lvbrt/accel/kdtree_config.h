#pragma once
// Build parameters of the SAH kd-tree and the named presets.

#include <string>
#include <vector>

namespace lvbrt {

struct KdTreeConfig {
  /// Cost of one traversal step, in the same unit as intersection_cost (SAH).
  float traversal_cost = 15;
  /// Cost of one ray–triangle test.
  float intersection_cost = 20;
  /// Share of the cost saved when one side of a split is empty (0..1). pbrt applies it to
  /// the intersection term only; Wald & Havran's lambda = 0.8 is a bonus of 0.2 on the whole
  /// cost (bonus_includes_traversal).
  float empty_bonus = 0.2f;
  bool bonus_includes_traversal = true;
  /// Maximum leaf depth; 0 means depth_base + 1.3·log2(N), capped at 60.
  int max_depth = 0;
  /// The constant of the depth rule: 8 is pbrt's 8 + 1.3·log2(N). The `default` preset uses
  /// 0, since with Wald–Havran's costs the SAH keeps cutting empty corners off clipped
  /// triangles down to the limit (docs/DECISIONS.md, "kd-tree depth").
  float depth_base = 8;
  /// Nodes with at most this many triangles become leaves without consulting the SAH
  /// (pbrt's maxPrims); 0 leaves the decision to the SAH.
  int leaf_triangles = 0;
  /// Leaves with more triangles than this are split even where the SAH advises a leaf
  /// (as long as a split plane exists and the depth allows).
  int max_leaf_triangles = 64;
  /// Splits that do not lower the cost that are tolerated on a path before it ends in a leaf.
  int bad_refine_limit = 3;

  /// Effective depth limit for n triangles.
  int depth_limit(std::size_t n) const;

  friend bool operator==(const KdTreeConfig&, const KdTreeConfig&) = default;
};

/// Names of the presets ("default", "paper", "pbrt", "wald-havran").
std::vector<std::string> kdtree_preset_names();

/// The named preset; throws InputError for an unknown name, listing the known ones.
KdTreeConfig kdtree_preset(const std::string& name);

}  // namespace lvbrt
