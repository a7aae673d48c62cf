// SAH kd-tree construction in O(N log N) (Wald & Havran 2006): split candidates are the
// sorted extents ("events") of the triangles clipped to the node cell; events are sorted once
// at the root and kept sorted by filtering, and only the triangles that straddle a split are
// clipped again, sorted and merged in.
//
// Memory is what this build spends its time on besides the SAH sweep and clipping, so:
// 8-byte events in one buffer per node (kdtree_events.h); subtrees below the parallel
// threshold keep their events in per-thread buffers reused depth by depth; and the nodes
// are written directly in their final layout (kdtree_subtree.h). The tree does not depend
// on the thread count (docs/DECISIONS.md, "kd-tree build").

#include <tbb/enumerable_thread_specific.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <stdexcept>

#include "lvbrt/accel/clip.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_events.h"
#include "lvbrt/accel/kdtree_memory.h"
#include "lvbrt/accel/kdtree_subtree.h"
#include "lvbrt/base/stopwatch.h"

namespace lvbrt {
namespace {

using kdbuild::AxisEvents;
using kdbuild::Event;
using kdbuild::NodeEvents;
using kdbuild::SubtreeWriter;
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

// Ends the lists of clipped events in partition(): `kSentinel < e` is false for every event
// (positions are finite).
constexpr Event kSentinel{std::numeric_limits<float>::infinity(), kStart};
bool is_sentinel(const Event& e) { return e.pos == kSentinel.pos; }

// Per-thread working memory, kept between nodes so that its vectors are allocated once per
// thread rather than once per node. Used only by code that does not wait for tasks, so a
// thread's copy is never used by two nodes at once.
struct BuildScratch {
  // Depths are capped at 60 (KdTreeConfig::depth_limit), so 64 levels always suffice; they
  // are sized once because ancestors hold references into them.
  explicit BuildScratch(std::size_t triangle_count) : side(triangle_count, kBoth), levels(64) {}
  std::vector<std::uint8_t> side;  // per triangle; kBoth outside partition()
  std::vector<std::uint32_t> straddling;
  std::vector<std::pair<Aabbf, Aabbf>> clipped;  // partition() in parallel: the straddling ones' boxes in the children
  AxisEvents new_left, new_right;  // events of the straddling triangles clipped to each child
  std::vector<std::uint32_t> leaf_triangles;
  std::vector<std::array<NodeEvents, 2>> levels;  // build_sequential(): children per relative depth
};

// Writes the events of `src` whose triangle lies on one side only to that side's output,
// merged with that side's sorted `extra` events, and returns how many each side got. Each
// `extra` ends with a sentinel that no event follows (kSentinel). The side of an event is a
// data-dependent coin flip, so it is not branched on: every event is stored at both cursors
// and each cursor advances if the event is its side's; hence each output needs room for one
// event more than it gets. An extra event goes before the first event of `src` that follows
// it, on either side: `src` is sorted, so that is where a merge would put it.
std::pair<std::size_t, std::size_t> filter_and_merge(std::span<const Event> src, const std::uint8_t* side,
                                                     const Event* extra_left, const Event* extra_right,
                                                     Event* left, Event* right) {
  Event* l = left;
  Event* r = right;
  for (const Event& e : src) {
    while (*extra_left < e) *l++ = *extra_left++;
    while (*extra_right < e) *r++ = *extra_right++;
    const std::uint8_t s = side[e.tri()];
    *l = e;
    *r = e;
    l += s == kLeftOnly;
    r += s == kRightOnly;
  }
  for (; !is_sentinel(*extra_left); ++extra_left) *l++ = *extra_left;
  for (; !is_sentinel(*extra_right); ++extra_right) *r++ = *extra_right;
  return {static_cast<std::size_t>(l - left), static_cast<std::size_t>(r - right)};
}

}  // namespace

class KdTreeBuilder {
 public:
  KdTreeBuilder(std::span<const TriangleVertices> input, const KdTreeConfig& config)
      : config_(config), scratch_([n = input.size()] { return BuildScratch(n); }) {
    if (input.size() > kdbuild::kMaxEventTriangle)
      throw std::length_error("kd-tree: more triangles than the node format can index");
    tree_.config_ = config;
    tree_.triangles_.assign(input.begin(), input.end());
  }

  KdTree run() {
    Stopwatch clock;
    const auto& tris = tree_.triangles_;
    // The root's events are written straight into its buffer: one pass counts them per
    // axis, a second writes them, and each axis is sorted in place.
    NodeEvents ev;
    Aabbf bounds;
    std::size_t n = 0;
    const auto finite_bounds = [&](std::uint32_t i) -> std::optional<Aabbf> {
      const Aabbf b = tris[i].bounds();
      if (!is_finite(b.lo) || !is_finite(b.hi)) return std::nullopt;  // never referenced
      return b;
    };
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      if (const std::optional<Aabbf> b = finite_bounds(i)) {
        bounds.extend(*b);
        for (int k = 0; k < 3; ++k) ev.begin[k + 1] += kdbuild::event_count(*b, k);
        ++n;
      }
    }
    for (int k = 0; k < 3; ++k) ev.begin[k + 1] += ev.begin[k];
    tree_.bounds_ = bounds;
    SubtreeWriter top(chunk_pool_);
    if (n == 0) {
      emit_leaf(NodeEvents{}, Aabbf{}, 0, top, scratch_.local());
    } else {
      kdbuild::resize_on_huge_pages(ev.events, ev.begin[3]);
      std::array<Event*, 3> cursor;
      for (int k = 0; k < 3; ++k) cursor[k] = ev.events.data() + ev.begin[k];
      for (std::uint32_t i = 0; i < tris.size(); ++i) {
        if (const std::optional<Aabbf> b = finite_bounds(i)) {
          for (int k = 0; k < 3; ++k) {
            if (kdbuild::event_count(*b, k) == 1) {
              *cursor[k]++ = Event::make(b->lo[k], i, kPlanar);
            } else {
              *cursor[k]++ = Event::make(b->lo[k], i, kStart);
              *cursor[k]++ = Event::make(b->hi[k], i, kEnd);
            }
          }
        }
      }
      const auto sort_axis = [&](int k) {
        std::vector<Event> scratch;
        kdbuild::radix_sort_events(std::span<Event>(ev.events).subspan(ev.begin[k], ev.begin[k + 1] - ev.begin[k]), scratch);
      };
      tbb::parallel_invoke([&] { sort_axis(0); }, [&] { sort_axis(1); }, [&] { sort_axis(2); });
      ev.triangles = n;
      max_depth_ = config_.depth_limit(n);
      build(std::move(ev), bounds, 0, 0, top);
    }
    top.write_to(tree_.nodes_, tree_.leaves_, tree_.indices_, tree_.leaf_of_node_);
    float max_abs = 0;
    if (!bounds.empty())
      for (int k = 0; k < 3; ++k) max_abs = std::max({max_abs, std::abs(bounds.lo[k]), std::abs(bounds.hi[k])});
    tree_.confirm_tolerance_ = 1e-5f * max_abs;
    // Independent passes over the nodes and over the leaves (disjoint statistics fields).
    tbb::parallel_invoke([&] { tree_.stats_.sah_cost = sah_cost(); }, [&] { tree_.compute_stats(); });
    tree_.stats_.build_seconds = clock.seconds();
    return std::move(tree_);
  }

 private:
  // Best SAH split over all axes; candidates strictly inside the cell only, so no child has
  // zero thickness. Ties go to the lower axis, then the lower position, then planar-left.
  // Large nodes sweep the three axes in parallel (the sweeps are independent and the pick
  // below is the one the sequential order would make).
  Split find_split(const NodeEvents& ev, const Aabbf& cell, std::size_t n) const {
    const double area = surface_area(cell.extent());
    if (!(area > 0)) return Split{};
    std::array<Split, 3> per_axis;
    const auto sweep = [&](int k) { per_axis[k] = best_split_on_axis(ev.axis(k), cell, k, n, area); };
    if (n > kParallelThreshold) {
      tbb::parallel_invoke([&] { sweep(0); }, [&] { sweep(1); }, [&] { sweep(2); });
    } else {
      for (int k = 0; k < 3; ++k) sweep(k);
    }
    Split best;
    for (const Split& candidate : per_axis)
      if (candidate.cost < best.cost) best = candidate;
    return best;
  }

  // The SAH sweep over one axis's sorted events (Wald & Havran, §4.2).
  Split best_split_on_axis(std::span<const Event> e, const Aabbf& cell, int k, std::size_t n, double area) const {
    Split best;
    const Vec3f ext = cell.extent();
    const double inv_area = 1.0 / area;
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const double cross_area = double(ext[k1]) * ext[k2];
    const double perimeter = double(ext[k1]) + ext[k2];
    std::size_t nl = 0, nr = n;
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
    return best;
  }

  void emit_leaf(const NodeEvents& ev, const Aabbf& cell, int depth, SubtreeWriter& out, BuildScratch& s) const {
    KdLeaf leaf;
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
    std::vector<std::uint32_t>& triangles = s.leaf_triangles;
    triangles.clear();
    for (const Event& e : ev.axis(0))
      if (e.type() != kEnd) triangles.push_back(e.tri());
    std::sort(triangles.begin(), triangles.end());
    out.add_leaf(leaf, triangles);
  }

  // The split to make, or none where the node becomes a leaf (the SAH termination rules).
  std::optional<Split> choose_split(const NodeEvents& ev, const Aabbf& cell, int depth, int& bad_refines) const {
    const std::size_t n = ev.triangles;
    if (n == 0 || depth >= max_depth_ || n <= static_cast<std::size_t>(config_.leaf_triangles)) return std::nullopt;
    const Split split = find_split(ev, cell, n);
    const double leaf_cost = config_.intersection_cost * double(n);
    if (split.axis < 0) return std::nullopt;
    if (split.cost > leaf_cost) ++bad_refines;
    const bool may_stop = n <= static_cast<std::size_t>(config_.max_leaf_triangles);
    if (may_stop && ((split.cost > 4 * leaf_cost && n < 16) || bad_refines > config_.bad_refine_limit ||
                     (split.cost >= leaf_cost && n <= 1)))
      return std::nullopt;
    return split;
  }

  static std::pair<Aabbf, Aabbf> child_cells(const Aabbf& cell, const Split& split) {
    Aabbf below = cell, above = cell;
    below.hi[split.axis] = split.pos;
    above.lo[split.axis] = split.pos;
    return {below, above};
  }

  // Builds the subtree of `cell` and appends it to `out` in depth-first order. Large nodes
  // build their children in parallel, each in buffers of its own; below the threshold the
  // whole subtree is built on this thread by build_sequential().
  void build(NodeEvents ev, const Aabbf& cell, int depth, int bad_refines, SubtreeWriter& out) {
    if (ev.triangles <= kParallelThreshold) return build_sequential(ev, cell, depth, bad_refines, out, scratch_.local(), 0);
    const std::optional<Split> split = choose_split(ev, cell, depth, bad_refines);
    if (!split) return emit_leaf(ev, cell, depth, out, scratch_.local());
    // Named copies, not a structured binding: clang before 16 cannot capture bindings in lambdas.
    const std::pair<Aabbf, Aabbf> cells = child_cells(cell, *split);
    const Aabbf& left_cell = cells.first;
    const Aabbf& right_cell = cells.second;
    NodeEvents left, right;
    // Isolated: while this thread waits for the partition's tasks it must not pick up
    // another node's work, which would use the same per-thread scratch.
    tbb::this_task_arena::isolate(
        [&] { partition(ev, *split, left_cell, right_cell, left, right, scratch_.local(), /*in_parallel=*/true); });
    ev.release();  // free the parent's events before descending

    const SubtreeWriter::Slot slot = out.reserve_inner();
    SubtreeWriter above(chunk_pool_);
    tbb::parallel_invoke([&] { build(std::move(left), left_cell, depth + 1, bad_refines, out); },
                         [&] { build(std::move(right), right_cell, depth + 1, bad_refines, above); });
    out.fill_inner(slot, split->axis, split->pos);
    out.splice(std::move(above));
  }

  // A subtree built on one thread, with no task waits (so nothing else runs on this thread
  // meanwhile and its scratch is this subtree's alone). The children of a node at relative
  // depth r are kept in the scratch's buffers for depth r + 1: the left subtree is complete
  // before the right child's buffers are needed again, and the buffers keep their capacity,
  // so after the first few nodes this allocates nothing.
  void build_sequential(const NodeEvents& ev, const Aabbf& cell, int depth, int bad_refines, SubtreeWriter& out,
                        BuildScratch& s, std::size_t relative_depth) {
    const std::optional<Split> split = choose_split(ev, cell, depth, bad_refines);
    if (!split) return emit_leaf(ev, cell, depth, out, s);
    const auto [left_cell, right_cell] = child_cells(cell, *split);
    NodeEvents& left = s.levels[relative_depth + 1][0];
    NodeEvents& right = s.levels[relative_depth + 1][1];
    partition(ev, *split, left_cell, right_cell, left, right, s);

    const SubtreeWriter::Slot slot = out.reserve_inner();
    build_sequential(left, left_cell, depth + 1, bad_refines, out, s, relative_depth + 1);
    out.fill_inner(slot, split->axis, split->pos);
    build_sequential(right, right_cell, depth + 1, bad_refines, out, s, relative_depth + 1);
  }

  // Splits the sorted events into the children's sorted events. Triangles on one side keep
  // their events; straddling ones are clipped to each child cell and their new events merged
  // in. `left` and `right` are overwritten (their buffers' capacity is reused). With
  // `in_parallel` (large nodes at the top, where cores would otherwise wait) the clipping and
  // the three axes are spread over tasks; the result is the same either way.
  void partition(const NodeEvents& ev, const Split& split, const Aabbf& left_cell, const Aabbf& right_cell,
                 NodeEvents& left, NodeEvents& right, BuildScratch& s, bool in_parallel = false) const {
    std::vector<std::uint8_t>& side = s.side;
    const int k = split.axis;
    const std::span<const Event> split_axis = ev.axis(k);
    // Each triangle gets at most one mark (its end, start or planar event decides).
    std::size_t left_count = 0, right_count = 0;
    for (const Event& e : split_axis) {
      if (e.type() == kEnd && e.pos <= split.pos) {
        side[e.tri()] = kLeftOnly;
        ++left_count;
      } else if (e.type() == kStart && e.pos >= split.pos) {
        side[e.tri()] = kRightOnly;
        ++right_count;
      } else if (e.type() == kPlanar) {
        const bool to_left = e.pos < split.pos || (e.pos == split.pos && split.planar_left);
        side[e.tri()] = to_left ? kLeftOnly : kRightOnly;
        ++(to_left ? left_count : right_count);
      }
    }
    s.straddling.clear();
    for (const Event& e : split_axis)
      if (e.type() == kStart && side[e.tri()] == kBoth) s.straddling.push_back(e.tri());
    for (int a = 0; a < 3; ++a) {
      s.new_left[a].clear();
      s.new_right[a].clear();
    }
    const auto add_clipped = [&](std::uint32_t t, const Aabbf& lb, const Aabbf& rb) {
      if (!lb.empty()) kdbuild::add_events(s.new_left, t, lb), ++left_count;
      if (!rb.empty()) kdbuild::add_events(s.new_right, t, rb), ++right_count;
    };
    if (in_parallel) {
      // Clipped in parallel into per-triangle slots, then added in the serial order.
      s.clipped.resize(s.straddling.size());
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.straddling.size(), 64), [&](const auto& range) {
        for (std::size_t i = range.begin(); i < range.end(); ++i) {
          const TriangleVertices& tri = tree_.triangles_[s.straddling[i]];
          s.clipped[i] = {clipped_bounds(tri, left_cell), clipped_bounds(tri, right_cell)};
        }
      });
      for (std::size_t i = 0; i < s.straddling.size(); ++i) add_clipped(s.straddling[i], s.clipped[i].first, s.clipped[i].second);
    } else {
      for (std::uint32_t t : s.straddling)
        add_clipped(t, clipped_bounds(tree_.triangles_[t], left_cell), clipped_bounds(tree_.triangles_[t], right_cell));
    }
    // Room for each axis: its parent events and new events, plus the one spare slot
    // filter_and_merge() needs; only what is written is touched.
    std::array<std::size_t, 4> left_room{}, right_room{};
    for (int a = 0; a < 3; ++a) {
      std::sort(s.new_left[a].begin(), s.new_left[a].end());
      std::sort(s.new_right[a].begin(), s.new_right[a].end());
      s.new_left[a].push_back(kSentinel);
      s.new_right[a].push_back(kSentinel);
      left_room[a + 1] = left_room[a] + ev.axis(a).size() + s.new_left[a].size();
      right_room[a + 1] = right_room[a] + ev.axis(a).size() + s.new_right[a].size();
    }
    left.events.resize(left_room[3]);
    right.events.resize(right_room[3]);
    const auto filter_axis = [&](int a, std::size_t left_at, std::size_t right_at) {
      return filter_and_merge(ev.axis(a), side.data(), s.new_left[a].data(), s.new_right[a].data(),
                              left.events.data() + left_at, right.events.data() + right_at);
    };
    left.begin[0] = right.begin[0] = 0;
    if (in_parallel) {
      // Each axis is written at the start of its room, then moved down behind the previous.
      std::array<std::pair<std::size_t, std::size_t>, 3> written;
      tbb::parallel_for(0, 3, [&](int a) { written[a] = filter_axis(a, left_room[a], right_room[a]); });
      for (int a = 0; a < 3; ++a) {
        if (a > 0) {  // ranges may overlap, the destination lying below
          std::copy_n(left.events.begin() + left_room[a], written[a].first, left.events.begin() + left.begin[a]);
          std::copy_n(right.events.begin() + right_room[a], written[a].second, right.events.begin() + right.begin[a]);
        }
        left.begin[a + 1] = left.begin[a] + written[a].first;
        right.begin[a + 1] = right.begin[a] + written[a].second;
      }
    } else {
      for (int a = 0; a < 3; ++a) {
        const auto [l, r] = filter_axis(a, left.begin[a], right.begin[a]);
        left.begin[a + 1] = left.begin[a] + l;
        right.begin[a + 1] = right.begin[a] + r;
      }
    }
    left.events.resize(left.begin[3]);
    right.events.resize(right.begin[3]);
    left.triangles = left_count;
    right.triangles = right_count;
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
  kdbuild::ChunkPool chunk_pool_;  // the writers' memory; outlives them (they live in run())
  KdTree tree_;
  int max_depth_ = 0;
  tbb::enumerable_thread_specific<BuildScratch> scratch_;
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
