// SAH kd-tree construction in O(N log N) (Wald & Havran 2006): split candidates are the
// sorted extents ("events") of the triangles clipped to the node cell; events are sorted once
// at the root and kept sorted by filtering, and only the triangles that straddle a split are
// clipped again, sorted and merged in.
//
// Memory is what this build spends its time on besides the SAH sweep, so: one event buffer
// per node (kdtree_events.h), per-thread scratch for the straddling triangles, and the nodes
// written directly in their final layout (kdtree_subtree.h).

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lvbrt/accel/clip.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_events.h"
#include "lvbrt/accel/kdtree_subtree.h"
#include "lvbrt/base/stopwatch.h"

namespace lvbrt {
namespace {

using kdbuild::AxisEvents;
using kdbuild::Event;
using kdbuild::NodeEvents;
using kdbuild::Subtree;
using kdbuild::kEnd;
using kdbuild::kPlanar;
using kdbuild::kStart;

enum Side : std::uint8_t { kBoth = 0, kLeftOnly = 1, kRightOnly = 2 };

// Subtrees with more triangles than this build their children in parallel.
constexpr std::size_t kParallelThreshold = 4096;

double surface_area(const Vec3f& e) { return 2.0 * (double(e.x) * e.y + double(e.y) * e.z + double(e.z) * e.x); }

struct Split {
  double cost = std::numeric_limits<double>::infinity();
  int axis = -1;
  float pos = 0;
  bool planar_left = true;
};

// Per-thread working memory of partition(), kept between nodes so that its vectors are
// allocated once per thread rather than once per node.
struct PartitionScratch {
  explicit PartitionScratch(std::size_t triangle_count) : side(triangle_count, kBoth) {}
  std::vector<std::uint8_t> side;  // per triangle; kBoth outside partition()
  std::vector<std::uint32_t> straddling;
  AxisEvents new_left, new_right;  // events of the straddling triangles clipped to each child
};

// Appends to `out` the events of `src` whose triangle is on `wanted` side, merged with the
// sorted `extra` (on ties, events of `src` first, as std::merge would).
void filter_and_merge(std::span<const Event> src, const std::vector<std::uint8_t>& side, Side wanted,
                      const std::vector<Event>& extra, std::vector<Event>& out) {
  std::size_t j = 0;
  for (const Event& e : src) {
    if (side[e.tri()] != wanted) continue;
    while (j < extra.size() && extra[j] < e) out.push_back(extra[j++]);
    out.push_back(e);
  }
  out.insert(out.end(), extra.begin() + static_cast<std::ptrdiff_t>(j), extra.end());
}

}  // namespace

class KdTreeBuilder {
 public:
  KdTreeBuilder(std::span<const TriangleVertices> input, const KdTreeConfig& config)
      : config_(config), scratch_([n = input.size()] { return PartitionScratch(n); }) {
    if (input.size() > kdbuild::kMaxEventTriangle)
      throw std::length_error("kd-tree: more triangles than the node format can index");
    tree_.config_ = config;
    tree_.triangles_.assign(input.begin(), input.end());
  }

  KdTree run() {
    Stopwatch clock;
    const auto& tris = tree_.triangles_;
    AxisEvents root;
    Aabbf bounds;
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      const Aabbf b = tris[i].bounds();
      if (!is_finite(b.lo) || !is_finite(b.hi)) continue;  // never referenced
      bounds.extend(b);
      kdbuild::add_events(root, i, b);
      ++n;
    }
    tree_.bounds_ = bounds;
    Subtree top;
    if (n == 0) {
      emit_leaf(NodeEvents{}, Aabbf{}, 0, top);
    } else {
      tbb::parallel_invoke([&] { std::sort(root[0].begin(), root[0].end()); },
                           [&] { std::sort(root[1].begin(), root[1].end()); },
                           [&] { std::sort(root[2].begin(), root[2].end()); });
      NodeEvents ev;
      ev.events.reserve(root[0].size() + root[1].size() + root[2].size());
      for (int k = 0; k < 3; ++k) {
        ev.begin[k] = ev.events.size();
        ev.events.insert(ev.events.end(), root[k].begin(), root[k].end());
        std::vector<Event>().swap(root[k]);
      }
      ev.begin[3] = ev.events.size();
      max_depth_ = config_.depth_limit(n);
      build(std::move(ev), bounds, 0, 0, top);
    }
    tree_.nodes_ = std::move(top.nodes);
    tree_.leaves_ = std::move(top.leaves);
    tree_.indices_ = std::move(top.indices);
    tree_.leaf_of_node_.assign(tree_.nodes_.size(), kNoHit);
    for (std::uint32_t i = 0; i < tree_.leaves_.size(); ++i) tree_.leaf_of_node_[tree_.leaves_[i].node] = i;
    float max_abs = 0;
    if (!bounds.empty())
      for (int k = 0; k < 3; ++k) max_abs = std::max({max_abs, std::abs(bounds.lo[k]), std::abs(bounds.hi[k])});
    tree_.confirm_tolerance_ = 1e-5f * max_abs;
    tree_.stats_.sah_cost = sah_cost();
    tree_.compute_stats();
    tree_.stats_.build_seconds = clock.seconds();
    return std::move(tree_);
  }

 private:
  // Best SAH split over all axes; candidates strictly inside the cell only, so no child has
  // zero thickness. Ties go to the lower axis, then the lower position, then planar-left.
  Split find_split(const NodeEvents& ev, const Aabbf& cell, std::size_t n) const {
    Split best;
    const Vec3f ext = cell.extent();
    const double area = surface_area(ext);
    if (!(area > 0)) return best;
    const double inv_area = 1.0 / area;
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double cross_area = double(ext[k1]) * ext[k2];
      const double perimeter = double(ext[k1]) + ext[k2];
      std::size_t nl = 0, nr = n;
      const std::span<const Event> e = ev.axis(k);
      for (std::size_t i = 0; i < e.size();) {
        const float p = e[i].pos;
        std::size_t ends = 0, planars = 0, starts = 0;
        while (i < e.size() && e[i].pos == p && e[i].type() == kEnd) ++ends, ++i;
        while (i < e.size() && e[i].pos == p && e[i].type() == kPlanar) ++planars, ++i;
        while (i < e.size() && e[i].pos == p && e[i].type() == kStart) ++starts, ++i;
        nr -= planars + ends;
        if (p > cell.lo[k] && p < cell.hi[k]) {
          const double left = double(p) - cell.lo[k], right = double(cell.hi[k]) - p;
          const double pl = 2.0 * (cross_area + left * perimeter) * inv_area;
          const double pr = 2.0 * (cross_area + right * perimeter) * inv_area;
          for (const bool planar_left : {true, false}) {
            const std::size_t a = nl + (planar_left ? planars : 0), b = nr + (planar_left ? 0 : planars);
            const double factor = (a == 0 || b == 0) ? 1.0 - config_.empty_bonus : 1.0;
            const double isect = config_.intersection_cost * (pl * a + pr * b);
            const double cost = config_.bonus_includes_traversal ? factor * (config_.traversal_cost + isect)
                                                                 : config_.traversal_cost + factor * isect;
            if (cost < best.cost) best = Split{cost, k, p, planar_left};
          }
        }
        nl += starts + planars;
      }
    }
    return best;
  }

  void emit_leaf(const NodeEvents& ev, const Aabbf& cell, int depth, Subtree& out) const {
    KdLeaf leaf;
    leaf.node = static_cast<std::uint32_t>(out.nodes.size());
    leaf.first = static_cast<std::uint32_t>(out.indices.size());
    for (const Event& e : ev.axis(0))
      if (e.type() != kEnd) out.indices.push_back(e.tri());
    std::sort(out.indices.begin() + leaf.first, out.indices.end());
    leaf.count = static_cast<std::uint32_t>(out.indices.size() - leaf.first);
    leaf.depth = static_cast<std::uint32_t>(depth);
    leaf.cell = cell;
    // The events are the clipped extents, so their extremes are the tight box.
    for (int k = 0; k < 3; ++k) {
      const std::span<const Event> e = ev.axis(k);
      if (!e.empty()) {
        leaf.tight.lo[k] = e.front().pos;
        leaf.tight.hi[k] = e.back().pos;
      }
    }
    out.nodes.push_back(KdNode::leaf(leaf.first, leaf.count));
    out.leaves.push_back(leaf);
  }

  // Builds the subtree of `cell` and appends it to `out` in depth-first order.
  void build(NodeEvents ev, const Aabbf& cell, int depth, int bad_refines, Subtree& out) {
    const std::size_t n = ev.triangle_count();
    if (n == 0 || depth >= max_depth_ || n <= static_cast<std::size_t>(config_.leaf_triangles))
      return emit_leaf(ev, cell, depth, out);
    const Split split = find_split(ev, cell, n);
    const double leaf_cost = config_.intersection_cost * double(n);
    if (split.axis < 0) return emit_leaf(ev, cell, depth, out);
    if (split.cost > leaf_cost) ++bad_refines;
    const bool may_stop = n <= static_cast<std::size_t>(config_.max_leaf_triangles);
    if (may_stop && ((split.cost > 4 * leaf_cost && n < 16) || bad_refines > config_.bad_refine_limit ||
                     (split.cost >= leaf_cost && n <= 1)))
      return emit_leaf(ev, cell, depth, out);

    Aabbf left_cell = cell, right_cell = cell;
    left_cell.hi[split.axis] = split.pos;
    right_cell.lo[split.axis] = split.pos;
    NodeEvents left, right;
    partition(ev, split, left_cell, right_cell, left, right);
    ev.release();  // free the parent's events before descending

    const std::size_t index = out.nodes.size();
    out.nodes.emplace_back();  // filled in once the above child's index is known
    if (n > kParallelThreshold) {
      Subtree above;
      tbb::parallel_invoke([&] { build(std::move(left), left_cell, depth + 1, bad_refines, out); },
                           [&] { build(std::move(right), right_cell, depth + 1, bad_refines, above); });
      out.nodes[index] = KdNode::inner(split.axis, split.pos, static_cast<std::uint32_t>(out.nodes.size()));
      out.append(above);
    } else {
      build(std::move(left), left_cell, depth + 1, bad_refines, out);
      out.nodes[index] = KdNode::inner(split.axis, split.pos, static_cast<std::uint32_t>(out.nodes.size()));
      build(std::move(right), right_cell, depth + 1, bad_refines, out);
    }
  }

  // Splits the sorted events into the children's sorted events. Triangles on one side keep
  // their events; straddling ones are clipped to each child cell and their new events merged in.
  void partition(const NodeEvents& ev, const Split& split, const Aabbf& left_cell, const Aabbf& right_cell,
                 NodeEvents& left, NodeEvents& right) {
    // The scratch is only used within this call (no task waits here), so a thread's copy is
    // never used by two nodes at once.
    PartitionScratch& s = scratch_.local();
    std::vector<std::uint8_t>& side = s.side;
    const int k = split.axis;
    const std::span<const Event> split_axis = ev.axis(k);
    for (const Event& e : split_axis) {
      if (e.type() == kEnd && e.pos <= split.pos) {
        side[e.tri()] = kLeftOnly;
      } else if (e.type() == kStart && e.pos >= split.pos) {
        side[e.tri()] = kRightOnly;
      } else if (e.type() == kPlanar) {
        const bool to_left = e.pos < split.pos || (e.pos == split.pos && split.planar_left);
        side[e.tri()] = to_left ? kLeftOnly : kRightOnly;
      }
    }
    s.straddling.clear();
    for (const Event& e : split_axis)
      if (e.type() == kStart && side[e.tri()] == kBoth) s.straddling.push_back(e.tri());
    for (int a = 0; a < 3; ++a) {
      s.new_left[a].clear();
      s.new_right[a].clear();
    }
    for (std::uint32_t t : s.straddling) {
      const Aabbf lb = clipped_bounds(tree_.triangles_[t], left_cell);
      const Aabbf rb = clipped_bounds(tree_.triangles_[t], right_cell);
      if (!lb.empty()) kdbuild::add_events(s.new_left, t, lb);
      if (!rb.empty()) kdbuild::add_events(s.new_right, t, rb);
    }
    // Exact sizes up front, so each child's buffer is allocated once.
    std::size_t left_total = 0, right_total = 0;
    for (const Event& e : ev.events) {
      left_total += side[e.tri()] == kLeftOnly;
      right_total += side[e.tri()] == kRightOnly;
    }
    for (int a = 0; a < 3; ++a) {
      std::sort(s.new_left[a].begin(), s.new_left[a].end());
      std::sort(s.new_right[a].begin(), s.new_right[a].end());
      left_total += s.new_left[a].size();
      right_total += s.new_right[a].size();
    }
    left.events.reserve(left_total);
    right.events.reserve(right_total);
    for (int a = 0; a < 3; ++a) {
      left.begin[a] = left.events.size();
      right.begin[a] = right.events.size();
      filter_and_merge(ev.axis(a), side, kLeftOnly, s.new_left[a], left.events);
      filter_and_merge(ev.axis(a), side, kRightOnly, s.new_right[a], right.events);
    }
    left.begin[3] = left.events.size();
    right.begin[3] = right.events.size();
    // Reset the marks for the next node partitioned on this thread.
    for (const Event& e : split_axis) side[e.tri()] = kBoth;
  }

  // Expected cost per ray under the SAH model. Summed over the nodes in depth-first order
  // (the order of the tree's layout), with the cells re-derived from the splits exactly as
  // the build derived them, so the value is reproducible bit for bit.
  double sah_cost() const {
    const Aabbf& root = tree_.bounds_;
    const double root_area = root.empty() ? 0 : surface_area(root.extent());
    double sum = 0;
    struct Pending {
      std::uint32_t node;
      Aabbf cell;
    };
    std::vector<Pending> stack{{0, root}};
    while (!stack.empty()) {
      const Pending at = stack.back();
      stack.pop_back();
      const KdNode& node = tree_.nodes_[at.node];
      const double p = root_area > 0 ? surface_area(at.cell.extent()) / root_area : 1.0;
      if (node.is_leaf()) {
        sum += config_.intersection_cost * p * double(node.triangle_count());
        continue;
      }
      sum += config_.traversal_cost * p;
      Aabbf below = at.cell, above = at.cell;
      below.hi[node.axis()] = node.split();
      above.lo[node.axis()] = node.split();
      stack.push_back({node.above_child(), above});
      stack.push_back({at.node + 1, below});
    }
    return sum;
  }

  KdTreeConfig config_;
  KdTree tree_;
  int max_depth_ = 0;
  tbb::enumerable_thread_specific<PartitionScratch> scratch_;
};

KdTree KdTree::build(std::span<const TriangleVertices> triangles, const KdTreeConfig& config) {
  return KdTreeBuilder(triangles, config).run();
}

void KdTree::compute_stats() {
  KdTreeStats& s = stats_;
  s.nodes = nodes_.size();
  s.leaves = leaves_.size();
  s.triangles = triangles_.size();
  s.triangle_references = indices_.size();
  double depth_sum = 0;
  for (const KdLeaf& leaf : leaves_) {
    s.empty_leaves += leaf.count == 0;
    s.max_leaf_depth = std::max(s.max_leaf_depth, leaf.depth);
    depth_sum += leaf.depth;
  }
  const std::size_t nonempty = s.leaves - s.empty_leaves;
  s.mean_leaf_depth = s.leaves ? depth_sum / double(s.leaves) : 0;
  s.mean_triangles_per_nonempty_leaf = nonempty ? double(s.triangle_references) / double(nonempty) : 0;
  s.references_per_triangle = s.triangles ? double(s.triangle_references) / double(s.triangles) : 0;
  s.memory_bytes = nodes_.size() * sizeof(KdNode) + indices_.size() * sizeof(std::uint32_t) +
                   leaves_.size() * sizeof(KdLeaf) + leaf_of_node_.size() * sizeof(std::uint32_t) +
                   triangles_.size() * sizeof(TriangleVertices);
}

}  // namespace lvbrt
