#include "lvbrt/lvb/lvb_builder.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "lvbrt/base/error.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/lvb/shaft.h"

namespace lvbrt {
namespace {

Aabbd to_double(const Aabbf& b) { return {Vec3d(b.lo), Vec3d(b.hi)}; }

Aabbd box_of(const KdLeaf& leaf, LvbBounds bounds) {
  return to_double(bounds == LvbBounds::kCell ? leaf.cell : leaf.tight);
}

struct Counters {
  std::vector<LvbLightStats> per_light;
};

// The paper's loop: every other non-empty leaf, candidate filter first.
bool blocked_reference(const KdTree& tree, const std::vector<std::uint32_t>& nonempty, std::uint32_t self,
                       const Shaft& shaft, const LvbOptions& options, LvbLightStats& stats) {
  const auto& leaves = tree.leaves();
  for (std::uint32_t other : nonempty) {
    if (other == self) continue;
    const Aabbd box = box_of(leaves[other], options.bounds);
    if (!shaft.candidate(box)) continue;
    ++stats.candidates;
    ++stats.box_tests;
    if (shaft.blocks(box, options.test)) return true;
  }
  return false;
}

struct SubtreeEntry {
  std::uint32_t node;
  Aabbf cell;
};

// Whether a non-empty leaf other than `self` in the subtree `root` may block: the walk prunes
// subtrees whose cell misses the shaft. A leaf's box lies inside every ancestor cell and both
// tests are monotone in the box, so no blocker is pruned away; a box that blocks by another
// test also passes both for every box containing it (Shaft::blocks), so that holds for every test.
bool subtree_blocks(const KdTree& tree, SubtreeEntry root, std::uint32_t self, const Shaft& shaft,
                    const LvbOptions& options, LvbLightStats& stats) {
  SubtreeEntry stack[128];
  int sp = 0;
  stack[sp++] = root;
  const auto& nodes = tree.nodes();
  while (sp > 0) {
    const SubtreeEntry e = stack[--sp];
    const Aabbd cell = to_double(e.cell);
    if (!shaft.candidate(cell) || !shaft.may_intersect(cell)) continue;
    const KdNode& n = nodes[e.node];
    if (n.is_leaf()) {
      const std::uint32_t id = tree.leaf_id(e.node);
      if (id == self || n.triangle_count() == 0) continue;
      const Aabbd box = box_of(tree.leaves()[id], options.bounds);
      ++stats.box_tests;
      if (shaft.candidate(box) && shaft.blocks(box, options.test)) return true;
      continue;
    }
    SubtreeEntry below{e.node + 1, e.cell}, above{n.above_child(), e.cell};
    below.cell.hi[n.axis()] = n.split();
    above.cell.lo[n.axis()] = n.split();
    stack[sp++] = above;
    stack[sp++] = below;
  }
  return false;
}

/// The subtrees beside the path from the root to a leaf, nearest first: together with the
/// leaf they cover the whole tree once. Blockers are most often the leaf's neighbours, which
/// these reach first.
class SiblingSubtrees {
 public:
  SiblingSubtrees(const KdTree& tree, const KdLeaf& leaf) {
    SubtreeEntry at{0, tree.bounds()};
    const Vec3f centre = leaf.cell.center();
    while (!tree.nodes()[at.node].is_leaf()) {
      const KdNode& n = tree.nodes()[at.node];
      SubtreeEntry below{at.node + 1, at.cell}, above{n.above_child(), at.cell};
      below.cell.hi[n.axis()] = n.split();
      above.cell.lo[n.axis()] = n.split();
      const bool go_above = centre[n.axis()] >= n.split();
      siblings_.push_back(go_above ? below : above);
      at = go_above ? above : below;
    }
    // A flat cell's centre can sit on an ancestor's split and lead elsewhere: then search all.
    if (at.node != leaf.node) siblings_.assign(1, SubtreeEntry{0, tree.bounds()});
  }
  /// Nearest first (deepest sibling first).
  auto begin() const { return siblings_.rbegin(); }
  auto end() const { return siblings_.rend(); }

 private:
  std::vector<SubtreeEntry> siblings_;
};

}  // namespace

LvbBounds parse_lvb_bounds(const std::string& name) {
  if (name == "cell") return LvbBounds::kCell;
  if (name == "tight") return LvbBounds::kTight;
  throw InputError("unknown LVB bounds '" + name + "' (expected cell or tight)");
}

const char* to_string(LvbBounds b) { return b == LvbBounds::kCell ? "cell" : "tight"; }

namespace {
constexpr std::pair<BlockerTest, const char*> kBlockerTestNames[] = {
    {BlockerTest::kConservative, "conservative"},
    {BlockerTest::kNaive, "naive"},
    {BlockerTest::kAllCorners, "all-corners"},
    {BlockerTest::kCentre, "centre"},
};
}  // namespace

BlockerTest parse_blocker_test(const std::string& name) {
  for (const auto& [test, text] : kBlockerTestNames)
    if (name == text) return test;
  throw InputError("unknown LVB test '" + name + "' (expected conservative, naive, all-corners or centre)");
}

const char* to_string(BlockerTest t) {
  for (const auto& [test, text] : kBlockerTestNames)
    if (t == test) return text;
  return "?";
}

double lvb_margin(const KdTree& tree) {
  double max_abs = 0;
  const Aabbf& b = tree.bounds();
  if (!b.empty())
    for (int k = 0; k < 3; ++k) max_abs = std::max({max_abs, double(std::abs(b.lo[k])), double(std::abs(b.hi[k]))});
  return double(tree.confirm_tolerance()) + kLvbRayStartSlack * max_abs;
}

LvbResult compute_lvb(const KdTree& tree, std::span<const Vec3d> lights, const LvbOptions& options) {
  Stopwatch clock;
  LvbResult result;
  result.margin = lvb_margin(tree);
  const auto& leaves = tree.leaves();
  result.table = LvbTable(leaves.size(), lights.size());
  std::vector<std::uint32_t> nonempty;
  for (std::uint32_t i = 0; i < leaves.size(); ++i)
    if (leaves[i].count > 0) nonempty.push_back(i);
  result.nonempty_leaves = nonempty.size();

  // Counters are sums of integers: per-thread partial sums combine to the same totals in any order.
  tbb::combinable<Counters> partial([&] { return Counters{std::vector<LvbLightStats>(lights.size())}; });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nonempty.size(), 64), [&](const auto& range) {
    Counters& c = partial.local();
    for (std::size_t i = range.begin(); i < range.end(); ++i) {
      const std::uint32_t id = nonempty[i];
      const Aabbd box = box_of(leaves[id], options.bounds);
      const SiblingSubtrees siblings(tree, leaves[id]);
      const auto blocked_hierarchical = [&](const Shaft& shaft, LvbLightStats& s) {
        for (const SubtreeEntry& subtree : siblings)
          if (subtree_blocks(tree, subtree, id, shaft, options, s)) return true;
        return false;
      };
      for (std::size_t l = 0; l < lights.size(); ++l) {
        LvbLightStats& s = c.per_light[l];
        const Shaft shaft(lights[l], box, result.margin);
        ++s.frustum_cases[shaft.frustum_count()];
        bool blocked = true;
        if (!shaft.light_inside())
          blocked = options.method == LvbMethod::kReference
                        ? blocked_reference(tree, nonempty, id, shaft, options, s)
                        : blocked_hierarchical(shaft, s);
        result.table.set(id, l, blocked);  // rows are per leaf: no two threads share a word
        s.culled_leaves += !blocked;
      }
    }
  });
  result.per_light.assign(lights.size(), LvbLightStats{});
  partial.combine_each([&](const Counters& c) {
    for (std::size_t l = 0; l < lights.size(); ++l) {
      LvbLightStats& t = result.per_light[l];
      const LvbLightStats& s = c.per_light[l];
      t.culled_leaves += s.culled_leaves;
      t.candidates += s.candidates;
      t.box_tests += s.box_tests;
      for (int k = 0; k < 4; ++k) t.frustum_cases[k] += s.frustum_cases[k];
    }
  });
  result.seconds = clock.seconds();
  return result;
}

}  // namespace lvbrt
