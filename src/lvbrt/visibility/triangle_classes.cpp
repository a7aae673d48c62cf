#include "lvbrt/visibility/triangle_classes.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "lvbrt/base/stopwatch.h"
#include "lvbrt/visibility/shadow_shaft.h"

namespace lvbrt {

const char* to_string(ShadowClass c) {
  switch (c) {
    case ShadowClass::kLit: return "lit";
    case ShadowClass::kShadowed: return "shadowed";
    case ShadowClass::kTest: return "test";
  }
  return "?";
}

ClassTable::ClassTable(std::size_t triangles, std::size_t lights, std::vector<std::uint32_t> roots,
                       std::vector<std::uint32_t> nodes)
    : triangles_(triangles), lights_(lights), roots_(std::move(roots)), nodes_(std::move(nodes)) {}

ShadowClass ClassTable::lookup(std::uint32_t triangle, std::uint32_t light, float uf, float vf) const {
  std::uint32_t e = roots_[std::size_t(light) * triangles_ + triangle];
  double u = uf, v = vf;
  while (is_split(e)) {
    const int k = descend_to_child(u, v);
    e = nodes_[4 * std::size_t(block_of(e)) + k];
  }
  return class_of(e);
}

namespace {

template <class Point>
std::array<Point, 3> child_of(const std::array<Point, 3>& p, int k, Point (*mid)(const Point&, const Point&)) {
  const Point m01 = mid(p[0], p[1]), m12 = mid(p[1], p[2]), m02 = mid(p[0], p[2]);
  switch (k) {
    case 0: return {p[0], m01, m02};
    case 1: return {m01, p[1], m12};
    case 2: return {m02, m12, p[2]};
    default: return {m12, m02, m01};
  }
}

std::array<double, 2> mid_uv(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return {(a[0] + b[0]) * 0.5, (a[1] + b[1]) * 0.5};
}

}  // namespace

std::array<std::array<double, 2>, 3> child_corners(const std::array<std::array<double, 2>, 3>& p, int k) {
  return child_of(p, k, &mid_uv);
}

namespace {

using Corners = std::array<Vec3d, 3>;

Vec3d mid(const Vec3d& a, const Vec3d& b) { return (a + b) * 0.5; }

// The four parts in the order lookup() numbers them: corner a, corner b, corner c, middle.
std::array<Corners, 4> split_part(const Corners& p) {
  return {child_of(p, 0, &mid), child_of(p, 1, &mid), child_of(p, 2, &mid), child_of(p, 3, &mid)};
}

double area(const Corners& p) { return 0.5 * length(cross(p[1] - p[0], p[2] - p[0])); }
double longest_edge(const Corners& p) {
  return std::max({length(p[1] - p[0]), length(p[2] - p[1]), length(p[0] - p[2])});
}

// One thread's scratch: the dedupe stamps of the candidate gathering and a traversal stack.
struct Scratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t round = 0;
  std::vector<std::pair<std::uint32_t, Aabbf>> stack;
  std::vector<std::vector<std::uint32_t>> lists;  // candidates per subdivision depth
  // The last blocker found for the current light, tried first on every part: neighbouring
  // triangles and parts are often shadowed by one occluder. Only a shortcut: any blocker is in
  // the candidate list too, so the classes do not depend on it.
  std::uint32_t blocker_hint = kNoHint;
  static constexpr std::uint32_t kNoHint = ~std::uint32_t{0};
};

// A chunk of triangles classified by one task, with its own node pool (merged in order).
struct Chunk {
  std::vector<std::uint32_t> roots;  // [light][triangle - first]
  std::vector<std::uint32_t> nodes;
  std::vector<LightClassStats> stats;
  bool budget_reached = false;
};

class Classifier {
 public:
  Classifier(const KdTree& tree, const ClassOptions& options, std::size_t node_budget)
      : tree_(tree), options_(options), node_budget_(node_budget) {}

  std::uint32_t classify(std::uint32_t tri, const Vec3f& light, Scratch& s, Chunk& out, LightClassStats& st) {
    const TriangleVertices& t = tree_.triangles()[tri];
    const Corners whole{Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)};
    const std::optional<ShadowShaft> shaft = make_shadow_shaft(t, whole, light);
    if (!shaft) return leaf(ShadowClass::kTest, area(whole), st);
    if (hinted_blocker(*shaft, s)) return leaf(ShadowClass::kShadowed, area(whole), st);
    if (s.lists.size() < std::size_t(options_.max_depth) + 1) s.lists.resize(options_.max_depth + 1);
    gather(*shaft, s, s.lists[0]);
    st.candidates += s.lists[0].size();
    return classify_part(whole, *shaft, 0, s, out, st);
  }

 private:
  bool hinted_blocker(const ShadowShaft& w, const Scratch& s) const {
    return s.blocker_hint != Scratch::kNoHint && shaft_blocked_by(w, tree_.triangles()[s.blocker_hint]);
  }

  std::uint32_t leaf(ShadowClass c, double a, LightClassStats& st) {
    switch (c) {
      case ShadowClass::kLit: st.area_lit += a, ++st.parts_lit; break;
      case ShadowClass::kShadowed: st.area_shadowed += a, ++st.parts_shadowed; break;
      case ShadowClass::kTest: st.area_test += a, ++st.parts_test; break;
    }
    return static_cast<std::uint32_t>(c);
  }

  // Every triangle with a point in a leaf cell the shaft may reach (the shaft's own triangle too).
  void gather(const ShadowShaft& w, Scratch& s, std::vector<std::uint32_t>& out) {
    out.clear();
    if (s.stamp.size() != tree_.triangles().size()) s.stamp.assign(tree_.triangles().size(), 0);
    if (++s.round == 0) {
      std::fill(s.stamp.begin(), s.stamp.end(), 0);
      s.round = 1;
    }
    const auto& nodes = tree_.nodes();
    if (nodes.empty()) return;
    s.stack.clear();
    s.stack.push_back({0, tree_.bounds()});
    while (!s.stack.empty()) {
      auto [index, cell] = s.stack.back();
      s.stack.pop_back();
      if (shaft_excludes_box(w, cell)) continue;
      const KdNode& n = nodes[index];
      if (n.is_leaf()) {
        const auto& indices = tree_.triangle_indices();
        for (std::uint32_t i = 0; i < n.triangle_count(); ++i) {
          const std::uint32_t tri = indices[n.first_triangle() + i];
          if (s.stamp[tri] == s.round) continue;
          s.stamp[tri] = s.round;
          out.push_back(tri);
        }
        continue;
      }
      const int axis = n.axis();
      Aabbf below = cell, above = cell;
      below.hi[axis] = n.split();
      above.lo[axis] = n.split();
      s.stack.push_back({n.above_child(), above});
      s.stack.push_back({index + 1, below});
    }
  }

  std::uint32_t classify_part(const Corners& part, const ShadowShaft& w, int depth, Scratch& s, Chunk& out,
                              LightClassStats& st) {
    // s.lists[depth] holds the candidates of the part's parent (or the gathered ones).
    std::vector<std::uint32_t>& mine = s.lists[depth];
    if (depth > 0 && hinted_blocker(w, s)) return leaf(ShadowClass::kShadowed, area(part), st);
    // A part that will not be split needs no candidate list: after the first candidate that
    // may block, only an occluder blocking everything can still change its class.
    const bool last = depth >= options_.max_depth || longest_edge(part) < options_.min_edge;
    std::size_t kept = 0;
    for (const std::uint32_t c : mine) {
      const TriangleVertices& tri = tree_.triangles()[c];
      if (!(last && kept > 0) && shaft_misses(w, tri)) continue;
      if (shaft_blocked_by(w, tri)) {
        s.blocker_hint = c;
        return leaf(ShadowClass::kShadowed, area(part), st);
      }
      if (kept == 0 || !last) mine[kept++] = c;
    }
    mine.resize(kept);
    if (kept == 0) return leaf(ShadowClass::kLit, area(part), st);
    if (last) return leaf(ShadowClass::kTest, area(part), st);
    if (out.nodes.size() + 4 > node_budget_) {
      out.budget_reached = true;
      return leaf(ShadowClass::kTest, area(part), st);
    }
    // Reserve the block first: children's own blocks follow it in the pool.
    const std::size_t block = out.nodes.size() / 4;
    out.nodes.resize(out.nodes.size() + 4);
    ++st.splits;
    const std::array<Corners, 4> parts = split_part(part);
    std::array<std::uint32_t, 4> entries{};
    for (int k = 0; k < 4; ++k) {
      const std::optional<ShadowShaft> sub = sub_shaft(w, parts[k]);
      if (!sub) {
        entries[k] = leaf(ShadowClass::kTest, area(parts[k]), st);
        continue;
      }
      s.lists[depth + 1].assign(mine.begin(), mine.end());
      entries[k] = classify_part(parts[k], *sub, depth + 1, s, out, st);
    }
    // Four parts of one class say no more than the whole part: drop the block (nothing was
    // appended after it, as none of the four split).
    if (std::all_of(entries.begin(), entries.end(), [&](std::uint32_t e) { return e == entries[0]; }) &&
        !ClassTable::is_split(entries[0])) {
      out.nodes.resize(4 * block);
      --st.splits;
      ++st.merged;
      return entries[0];
    }
    for (int k = 0; k < 4; ++k) out.nodes[4 * block + k] = entries[k];
    return static_cast<std::uint32_t>(block << 2) | ClassTable::kSplit;
  }

  const KdTree& tree_;
  const ClassOptions& options_;
  std::size_t node_budget_;
};

}  // namespace

ClassResult compute_triangle_classes(const KdTree& tree, std::span<const Vec3f> lights, const ClassOptions& options,
                                     const ClassProgress& progress) {
  const Stopwatch clock;
  const std::size_t n = tree.triangles().size();
  const std::size_t light_count = lights.size();
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  // The budget is shared out by chunk, so what is subdivided does not depend on scheduling.
  const std::size_t root_bytes = n * light_count * sizeof(std::uint32_t);
  const std::size_t node_bytes = options.max_bytes > root_bytes ? options.max_bytes - root_bytes : 0;
  const std::size_t budget_per_chunk = chunks ? node_bytes / sizeof(std::uint32_t) / chunks : 0;
  std::vector<Chunk> parts(chunks);
  tbb::enumerable_thread_specific<Scratch> scratch;
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    Scratch& s = scratch.local();
    for (std::size_t ci = r.begin(); ci != r.end(); ++ci) {
      Chunk& c = parts[ci];
      const std::size_t first = ci * kChunk, last = std::min(n, first + kChunk);
      c.roots.resize(light_count * (last - first));
      c.stats.resize(light_count);
      Classifier classifier(tree, options, budget_per_chunk);
      for (std::size_t l = 0; l < light_count; ++l) {
        s.blocker_hint = Scratch::kNoHint;
        for (std::size_t t = first; t < last; ++t)
          c.roots[l * (last - first) + (t - first)] =
              classifier.classify(static_cast<std::uint32_t>(t), lights[l], s, c, c.stats[l]);
      }
      if (progress) progress(done += last - first, n);
    }
  });

  ClassResult result;
  result.lights.resize(light_count);
  std::vector<std::uint32_t> roots(n * light_count);
  std::vector<std::uint32_t> nodes;
  // Concatenate the pools in chunk order, moving each split entry's block index by the offset.
  const auto relocate = [](std::uint32_t e, std::size_t offset) {
    return ClassTable::is_split(e) ? static_cast<std::uint32_t>((ClassTable::block_of(e) + offset) << 2) | ClassTable::kSplit
                                   : e;
  };
  for (std::size_t ci = 0; ci < chunks; ++ci) {
    const Chunk& c = parts[ci];
    const std::size_t offset = nodes.size() / 4;
    const std::size_t first = ci * kChunk, count = std::min(n, first + kChunk) - first;
    for (const std::uint32_t e : c.nodes) nodes.push_back(relocate(e, offset));
    for (std::size_t l = 0; l < light_count; ++l) {
      for (std::size_t t = 0; t < count; ++t) roots[l * n + first + t] = relocate(c.roots[l * count + t], offset);
      LightClassStats& s = result.lights[l];
      const LightClassStats& p = c.stats[l];
      s.area_lit += p.area_lit, s.area_shadowed += p.area_shadowed, s.area_test += p.area_test;
      s.parts_lit += p.parts_lit, s.parts_shadowed += p.parts_shadowed, s.parts_test += p.parts_test;
      s.splits += p.splits, s.merged += p.merged, s.candidates += p.candidates;
    }
    result.budget_reached |= c.budget_reached;
  }
  result.table = ClassTable(n, light_count, std::move(roots), std::move(nodes));
  result.seconds = clock.seconds();
  return result;
}

}  // namespace lvbrt
