// SAH kd-tree construction in O(N log N) (Wald & Havran 2006): split candidates are the
// sorted extents ("events") of the triangles clipped to the node cell; events are sorted once
// at the root and kept sorted by filtering, and only the triangles that straddle a split are
// clipped again and re-sorted.

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include "lvbrt/accel/clip.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/base/stopwatch.h"

namespace lvbrt {
namespace {

enum EventType : std::uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };

struct Event {
  float pos;
  std::uint32_t tri;
  std::uint32_t type;
  // Wald–Havran order: by position, then end < planar < start.
  bool operator<(const Event& o) const { return pos < o.pos || (pos == o.pos && type < o.type); }
};

using Events = std::array<std::vector<Event>, 3>;

enum Side : std::uint8_t { kBoth = 0, kLeftOnly = 1, kRightOnly = 2 };

// Subtrees with more triangles than this build their children in parallel.
constexpr std::size_t kParallelThreshold = 4096;

struct BuildNode {
  int axis = -1;  // -1: leaf
  float split = 0;
  std::unique_ptr<BuildNode> below, above;
  std::vector<std::uint32_t> triangles;  // leaves only
  Aabbf cell, tight;
  std::uint32_t depth = 0;
};

double surface_area(const Vec3f& e) { return 2.0 * (double(e.x) * e.y + double(e.y) * e.z + double(e.z) * e.x); }

void add_events(Events& ev, std::uint32_t tri, const Aabbf& box) {
  for (int k = 0; k < 3; ++k) {
    if (box.lo[k] == box.hi[k]) {
      ev[k].push_back({box.lo[k], tri, kPlanar});
    } else {
      ev[k].push_back({box.lo[k], tri, kStart});
      ev[k].push_back({box.hi[k], tri, kEnd});
    }
  }
}

struct Split {
  double cost = std::numeric_limits<double>::infinity();
  int axis = -1;
  float pos = 0;
  bool planar_left = true;
};

}  // namespace

class KdTreeBuilder {
 public:
  KdTreeBuilder(std::span<const TriangleVertices> input, const KdTreeConfig& config) : config_(config) {
    tree_.config_ = config;
    tree_.triangles_.assign(input.begin(), input.end());
  }

  KdTree run() {
    Stopwatch clock;
    const auto& tris = tree_.triangles_;
    Events root;
    Aabbf bounds;
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      const Aabbf b = tris[i].bounds();
      if (!is_finite(b.lo) || !is_finite(b.hi)) continue;  // never referenced
      bounds.extend(b);
      add_events(root, i, b);
      ++n;
    }
    tree_.bounds_ = bounds;
    side_of_ = tbb::enumerable_thread_specific<std::vector<std::uint8_t>>(std::vector<std::uint8_t>(tris.size(), kBoth));
    std::unique_ptr<BuildNode> top;
    if (n == 0) {
      top = std::make_unique<BuildNode>();
    } else {
      tbb::parallel_invoke([&] { std::sort(root[0].begin(), root[0].end()); },
                           [&] { std::sort(root[1].begin(), root[1].end()); },
                           [&] { std::sort(root[2].begin(), root[2].end()); });
      max_depth_ = config_.depth_limit(n);
      top = build(std::move(root), bounds, 0, 0);
    }
    root_area_ = bounds.empty() ? 0 : surface_area(bounds.extent());
    const std::size_t node_count = 2 * leaf_count_.load() + 1;
    tree_.nodes_.reserve(node_count);
    tree_.leaf_of_node_.reserve(node_count);
    tree_.leaves_.reserve(leaf_count_.load() + 1);
    tree_.indices_.reserve(reference_count_.load());
    flatten(*top);
    float max_abs = 0;
    if (!bounds.empty())
      for (int k = 0; k < 3; ++k) max_abs = std::max({max_abs, std::abs(bounds.lo[k]), std::abs(bounds.hi[k])});
    tree_.confirm_tolerance_ = 1e-5f * max_abs;
    tree_.stats_.sah_cost = sah_cost_;
    tree_.compute_stats();
    tree_.stats_.build_seconds = clock.seconds();
    return std::move(tree_);
  }

 private:
  static std::size_t count_triangles(const Events& ev) {
    std::size_t n = 0;
    for (const Event& e : ev[0]) n += e.type != kEnd;
    return n;
  }

  // Best SAH split over all axes; candidates strictly inside the cell only, so no child has
  // zero thickness.
  Split find_split(const Events& ev, const Aabbf& cell, std::size_t n) const {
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
      const auto& e = ev[k];
      for (std::size_t i = 0; i < e.size();) {
        const float p = e[i].pos;
        std::size_t ends = 0, planars = 0, starts = 0;
        while (i < e.size() && e[i].pos == p && e[i].type == kEnd) ++ends, ++i;
        while (i < e.size() && e[i].pos == p && e[i].type == kPlanar) ++planars, ++i;
        while (i < e.size() && e[i].pos == p && e[i].type == kStart) ++starts, ++i;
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

  std::unique_ptr<BuildNode> make_leaf(const Events& ev, const Aabbf& cell, int depth) {
    auto leaf = std::make_unique<BuildNode>();
    leaf->cell = cell;
    leaf->depth = static_cast<std::uint32_t>(depth);
    for (const Event& e : ev[0])
      if (e.type != kEnd) leaf->triangles.push_back(e.tri);
    std::sort(leaf->triangles.begin(), leaf->triangles.end());
    leaf_count_.fetch_add(1, std::memory_order_relaxed);
    reference_count_.fetch_add(leaf->triangles.size(), std::memory_order_relaxed);
    // The events are the clipped extents, so their extremes are the tight box.
    for (int k = 0; k < 3; ++k)
      if (!ev[k].empty()) {
        leaf->tight.lo[k] = ev[k].front().pos;
        leaf->tight.hi[k] = ev[k].back().pos;
      }
    return leaf;
  }

  std::unique_ptr<BuildNode> build(Events ev, const Aabbf& cell, int depth, int bad_refines) {
    const std::size_t n = count_triangles(ev);
    if (n == 0 || depth >= max_depth_ || n <= static_cast<std::size_t>(config_.leaf_triangles))
      return make_leaf(ev, cell, depth);
    const Split split = find_split(ev, cell, n);
    const double leaf_cost = config_.intersection_cost * double(n);
    if (split.axis < 0) return make_leaf(ev, cell, depth);
    if (split.cost > leaf_cost) ++bad_refines;
    const bool may_stop = n <= static_cast<std::size_t>(config_.max_leaf_triangles);
    if (may_stop && ((split.cost > 4 * leaf_cost && n < 16) || bad_refines > config_.bad_refine_limit ||
                     (split.cost >= leaf_cost && n <= 1)))
      return make_leaf(ev, cell, depth);

    Aabbf left_cell = cell, right_cell = cell;
    left_cell.hi[split.axis] = split.pos;
    right_cell.lo[split.axis] = split.pos;
    Events left, right;
    partition(ev, split, left_cell, right_cell, left, right);
    ev = Events{};  // free the parent's events before descending

    auto node = std::make_unique<BuildNode>();
    node->axis = split.axis;
    node->split = split.pos;
    node->cell = cell;
    node->depth = static_cast<std::uint32_t>(depth);
    const auto build_left = [&] { node->below = build(std::move(left), left_cell, depth + 1, bad_refines); };
    const auto build_right = [&] { node->above = build(std::move(right), right_cell, depth + 1, bad_refines); };
    if (n > kParallelThreshold) {
      tbb::parallel_invoke(build_left, build_right);
    } else {
      build_left();
      build_right();
    }
    return node;
  }

  // Splits the sorted events into the children's sorted events. Triangles on one side keep
  // their events; straddling ones are clipped to each child cell and their new events merged in.
  void partition(const Events& ev, const Split& split, const Aabbf& left_cell, const Aabbf& right_cell,
                 Events& left, Events& right) {
    // The scratch marks are only used within this call (no task waits here), so a thread's
    // copy is never used by two builds at once.
    std::vector<std::uint8_t>& side = side_of_.local();
    const int k = split.axis;
    std::vector<std::uint32_t> straddling;
    for (const Event& e : ev[k]) {
      if (e.type == kEnd && e.pos <= split.pos) {
        side[e.tri] = kLeftOnly;
      } else if (e.type == kStart && e.pos >= split.pos) {
        side[e.tri] = kRightOnly;
      } else if (e.type == kPlanar) {
        const bool to_left = e.pos < split.pos || (e.pos == split.pos && split.planar_left);
        side[e.tri] = to_left ? kLeftOnly : kRightOnly;
      }
    }
    for (const Event& e : ev[k])
      if (e.type == kStart && side[e.tri] == kBoth) straddling.push_back(e.tri);
    Events new_left, new_right;
    for (std::uint32_t t : straddling) {
      const Aabbf lb = clipped_bounds(tree_.triangles_[t], left_cell);
      const Aabbf rb = clipped_bounds(tree_.triangles_[t], right_cell);
      if (!lb.empty()) add_events(new_left, t, lb);
      if (!rb.empty()) add_events(new_right, t, rb);
    }
    for (int a = 0; a < 3; ++a) {
      // Exact sizes up front: large event arrays are the bulk of the build's allocations.
      std::size_t nl = 0, nr = 0;
      for (const Event& e : ev[a]) {
        nl += side[e.tri] == kLeftOnly;
        nr += side[e.tri] == kRightOnly;
      }
      left[a].reserve(nl + new_left[a].size());
      right[a].reserve(nr + new_right[a].size());
      for (const Event& e : ev[a]) {
        if (side[e.tri] == kLeftOnly) left[a].push_back(e);
        else if (side[e.tri] == kRightOnly) right[a].push_back(e);
      }
      merge_into(left[a], new_left[a]);
      merge_into(right[a], new_right[a]);
    }
    // Reset the marks for the next node built on this thread.
    for (const Event& e : ev[k]) side[e.tri] = kBoth;
  }

  static void merge_into(std::vector<Event>& sorted, std::vector<Event>& extra) {
    if (extra.empty()) return;
    std::sort(extra.begin(), extra.end());
    const std::size_t mid = sorted.size();
    sorted.insert(sorted.end(), extra.begin(), extra.end());
    std::inplace_merge(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  }

  // Depth-first layout: a node, then its below subtree, then its above subtree.
  void flatten(const BuildNode& n) {
    const std::uint32_t index = static_cast<std::uint32_t>(tree_.nodes_.size());
    tree_.nodes_.emplace_back();
    tree_.leaf_of_node_.push_back(kNoHit);
    const double p = root_area_ > 0 ? surface_area(n.cell.extent()) / root_area_ : 1.0;
    if (n.axis < 0) {
      KdLeaf leaf;
      leaf.node = index;
      leaf.first = static_cast<std::uint32_t>(tree_.indices_.size());
      leaf.count = static_cast<std::uint32_t>(n.triangles.size());
      leaf.depth = n.depth;
      leaf.cell = n.cell;
      leaf.tight = n.tight;
      tree_.leaf_of_node_[index] = static_cast<std::uint32_t>(tree_.leaves_.size());
      tree_.leaves_.push_back(leaf);
      tree_.indices_.insert(tree_.indices_.end(), n.triangles.begin(), n.triangles.end());
      tree_.nodes_[index] = KdNode::leaf(leaf.first, leaf.count);
      sah_cost_ += config_.intersection_cost * p * double(leaf.count);
      return;
    }
    sah_cost_ += config_.traversal_cost * p;
    flatten(*n.below);
    const std::uint32_t above = static_cast<std::uint32_t>(tree_.nodes_.size());
    flatten(*n.above);
    tree_.nodes_[index] = KdNode::inner(n.axis, n.split, above);
  }

  KdTreeConfig config_;
  KdTree tree_;
  int max_depth_ = 0;
  double root_area_ = 0;
  double sah_cost_ = 0;
  tbb::enumerable_thread_specific<std::vector<std::uint8_t>> side_of_;
  std::atomic<std::size_t> leaf_count_{0}, reference_count_{0};  // for reserving the arrays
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
