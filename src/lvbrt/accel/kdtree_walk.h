#pragma once
// One ray's front-to-back walk of the kd-tree, one node at a time. The single-ray traversal
// (kdtree_traverse.cpp) is this walk run to the end; the hardware simulator's traversal units
// run it a node per pass (sim/units), so both visit the same nodes and leaves in the same
// order with the same float operations, and their answers are bit-identical.
//
// A walk is a loop of: next(far) -> the node to fetch (entries starting beyond `far`, the
// closest hit so far, are dropped on the way); step() on that node -> an inner node's
// children are decided (the walk descends, maybe pushing the far child) or the node is a
// leaf; after a leaf, pop() -> the next entry.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_traverse_common.h"

namespace lvbrt::kd_detail {

class KdWalk {
 public:
  enum class Step : std::uint8_t { kInner, kLeaf, kEmptyLeaf };

  /// Starts at the root; false when the ray misses the tree (then the walk is over).
  bool start(const KdTree& tree, const Ray& ray) {
    const Vec3f inv_dir = inverse_direction(ray);
    if (!root_interval(tree, ray, inv_dir, t0_, t1_)) return false;
    for (int k = 0; k < 3; ++k) org_[k] = ray.org[k], inv_[k] = inv_dir[k], dir_[k] = ray.dir[k];
    node_ = 0;
    sp_ = 0;
    return true;
  }

  /// Drops the entries that start beyond `far` (the rest of the ray lies beyond the closest
  /// hit); false when none is left (the walk is over). Then node() is the node to fetch.
  bool next(float far) {
    while (far < t0_) {
      if (sp_ == 0) return false;
      pop_entry();
    }
    return true;
  }

  /// The fetched node's step: an inner node decides which children the ray enters (the walk
  /// descends into the first, pushing the second when both are entered); a leaf is reported,
  /// and the caller visits it (kLeaf) or skips it (kEmptyLeaf), then calls pop().
  Step step(const KdNode& n) {
    if (n.is_leaf()) return n.triangle_count() != 0 ? Step::kLeaf : Step::kEmptyLeaf;
    const int axis = n.axis();
    const float split = n.split();
    const float o = org_[axis];
    const bool below_first = o < split || (o == split && dir_[axis] <= 0.0f);
    const std::uint32_t first = below_first ? node_ + 1 : n.above_child();
    const std::uint32_t second = below_first ? n.above_child() : node_ + 1;
    if (dir_[axis] == 0.0f) {  // parallel to the plane: one side, or both if in it
      if (o == split) push(second, t0_, t1_);
      node_ = first;
      return Step::kInner;
    }
    const float t_split = (split - o) * inv_[axis];
    // Rounding in t_split, t0 and t1 must never send a ray that crosses the plane at its hit
    // point to one side only: the two triangles sharing an edge in the plane may sit in
    // different leaves. The comparisons allow for that error and visit both sides near it.
    const float tol = kTimeTolerance * (std::abs(t_split) + std::max(std::abs(split), std::abs(o)) * std::abs(inv_[axis]));
    // The sign of t_split is exact (float subtraction keeps the sign), so a plane at or behind
    // the origin, which `first` already faces away from, needs no allowance.
    if (t_split <= 0.0f || t_split - tol > t1_) {
      node_ = first;
    } else if (t_split + tol < t0_) {
      node_ = second;
    } else {
      push(second, std::max(t0_, t_split - tol), t1_);
      node_ = first;
      t1_ = std::min(t1_, t_split + tol);
    }
    return Step::kInner;
  }

  /// After a leaf: continues with the last pushed entry; false when there is none.
  bool pop() {
    if (sp_ == 0) return false;
    pop_entry();
    return true;
  }

  std::uint32_t node() const { return node_; }
  float t0() const { return t0_; }
  float t1() const { return t1_; }
  /// Entries on the stack.
  int depth() const { return sp_; }

 private:
  struct Entry {
    std::uint32_t node;
    float t0, t1;
  };
  void push(std::uint32_t node, float t0, float t1) { stack_[sp_++] = {node, t0, t1}; }
  void pop_entry() {
    --sp_;
    node_ = stack_[sp_].node;
    t0_ = stack_[sp_].t0;
    t1_ = stack_[sp_].t1;
  }

  // Plain arrays: the split axis indexes them without branching.
  float org_[3], inv_[3], dir_[3];
  std::uint32_t node_ = 0;
  float t0_ = 0, t1_ = 0;
  int sp_ = 0;
  Entry stack_[kStackSize];
};

}  // namespace lvbrt::kd_detail
