// Packet traversal of the kd-tree (after Wald's coherent ray packets): up to kPacketWidth rays
// walk the tree together, one SIMD step per node for all of them. Each lane keeps its own
// interval and activity mask and makes, with the same float operations in the same order, the
// decision its ray makes in the single-ray traversal (kdtree_traverse.cpp), so each lane reaches
// exactly the nodes that ray reaches. Leaves are tested per lane with the single-ray leaf code.
// Any hit: the order of leaves does not change the answer. Closest hit: the order does (ties,
// leaf confirmation), so a lane that wants both children in the other order than the packet's
// leaves the packet and is traced alone.

// Without AVX, GCC warns that 32-byte vector arguments have another ABI; every function
// passing them has internal linkage here, so no ABI is crossed.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "lvbrt/accel/kdtree_packet.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <vector>

#if defined(__AVX__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "lvbrt/accel/kdtree_traverse_common.h"

namespace lvbrt::kd_detail {
namespace {

constexpr int W = kPacketWidth;
static_assert(W <= 32, "lane masks are 32-bit");

// GCC vector extensions: plain element-wise float operations (no FMA under -ffp-contract=off),
// compiled to AVX/AVX-512 with -march=native and to pairs of SSE instructions without.
using VFloat = float __attribute__((vector_size(4 * W)));
using VMask = std::int32_t __attribute__((vector_size(4 * W)));  // lanes are 0 or -1

VFloat splat(float s) {
  VFloat v;
  for (int i = 0; i < W; ++i) v[i] = s;
  return v;
}
VFloat vabs(VFloat x) { return reinterpret_cast<VFloat>(reinterpret_cast<VMask>(x) & 0x7fffffff); }
// std::max(a, b) and std::min(a, b) exactly, NaNs included.
VFloat vmax(VFloat a, VFloat b) { return a < b ? b : a; }
VFloat vmin(VFloat a, VFloat b) { return b < a ? b : a; }

unsigned lane_bits(VMask m) {
#if defined(__AVX512F__)
  if constexpr (W == 16) {
    __m512i all;
    std::memcpy(&all, &m, sizeof all);
    return _mm512_cmplt_epi32_mask(all, _mm512_setzero_si512());
  }
#endif
#if defined(__AVX__)
  if constexpr (W % 8 == 0) {
    unsigned bits = 0;
    for (int h = 0; h < W / 8; ++h) {
      __m256 half;
      std::memcpy(&half, reinterpret_cast<const char*>(&m) + 32 * h, sizeof half);
      bits |= static_cast<unsigned>(_mm256_movemask_ps(half)) << (8 * h);
    }
    return bits;
  }
#endif
  unsigned bits = 0;
  for (int i = 0; i < W; ++i) bits |= (m[i] != 0 ? 1u : 0u) << i;
  return bits;
}
bool any(VMask m) { return lane_bits(m) != 0; }

// Calls f(lane) for every set bit.
template <class F>
void for_each_lane(unsigned bits, F&& f) {
  while (bits) {
    f(std::countr_zero(bits));
    bits &= bits - 1;
  }
}

struct PacketRays {
  VFloat org[3], dir[3], inv[3];
  VFloat t0, t1;  // root intervals
  VMask valid;    // lanes whose ray enters the tree
};

// The lanes' root intervals: root_interval() (kdtree_traverse_common.h) for all lanes at once,
// with the same float operations in the same order, so every interval is bit-identical.
PacketRays load_packet(const KdTree& tree, std::span<const Ray* const> rays) {
  PacketRays p{};
  VFloat tmin, tmax;
  VMask used;
  for (int i = 0; i < W; ++i) {
    // Unused lanes copy lane 0's ray so that their arithmetic stays tame; they are never active.
    const bool in_use = i < static_cast<int>(rays.size());
    const Ray& ray = *rays[in_use ? i : 0];
    for (int k = 0; k < 3; ++k) {
      p.org[k][i] = ray.org[k];
      p.dir[k][i] = ray.dir[k];
    }
    tmin[i] = ray.tmin;
    tmax[i] = ray.tmax;
    used[i] = in_use ? -1 : 0;
  }
  const VFloat one = splat(1.0f), zero = splat(0.0f);
  for (int k = 0; k < 3; ++k) p.inv[k] = one / p.dir[k];
  p.valid = VMask{};
  p.t0 = zero;
  p.t1 = zero;
  const Aabbf& box = tree.bounds();
  if (tree.nodes().empty() || box.empty()) return p;
  // clip_to_box: t0 and t1 only move inwards, so checking t0 > t1 after every axis, as the
  // scalar code does before returning early, leaves the same lanes valid.
  VFloat t0 = tmin, t1 = tmax;
  VMask ok = used;
  VFloat scale = zero;  // box_scale
  for (int k = 0; k < 3; ++k) {
    const VFloat lo = splat(box.lo[k]), hi = splat(box.hi[k]);
    const VFloat o = p.org[k], inv = p.inv[k];
    const VMask parallel = p.dir[k] == zero;
    const VFloat a = (lo - o) * inv, b = (hi - o) * inv;
    const VMask swapped = a > b;
    const VFloat near = swapped ? b : a, far = swapped ? a : b;
    t0 = parallel ? t0 : vmax(t0, near);
    t1 = parallel ? t1 : vmin(t1, far);
    ok &= parallel ? ~((o < lo) | (o > hi)) : ~(t0 > t1);
    const VFloat magnitude = vmax(vmax(vabs(lo), vabs(hi)), vabs(o));
    scale = parallel ? scale : vmax(scale, magnitude * vabs(inv));
  }
  const VFloat slack = splat(kTimeTolerance) * (vabs(t0) + vabs(t1) + scale);
  p.valid = ok;
  p.t0 = ok ? vmax(tmin, t0 - slack) : zero;
  p.t1 = ok ? t1 + slack : zero;
  return p;
}

bool is_empty_leaf(const KdNode& n) { return n.is_leaf() && n.triangle_count() == 0; }

struct PacketEntry {
  VFloat t0, t1;
  VMask active;
  std::uint32_t node;
};

// The packet walk. `leaves.far()` gives the lanes' current far bounds (closest hits so far),
// `leaves.visit(node, active)` processes a non-empty leaf for the active lanes and returns the
// lanes that are finished. With kKeepOrder, a lane that needs the children in the other order
// than the packet takes is dropped; the returned mask names those lanes.
template <bool kKeepOrder, class Leaves>
VMask traverse_packet(const KdTree& tree, const PacketRays& p, Leaves& leaves) {
  const KdNode* nodes = tree.nodes().data();
  const VFloat zero = splat(0.0f);
  const VFloat tolerance = splat(kTimeTolerance);
  PacketEntry stack[kStackSize];
  int sp = 0;
  std::uint32_t node = 0;
  VMask active = p.valid;
  VFloat t0 = p.t0, t1 = p.t1;
  VMask finished{}, dropped{};
  if (!any(active)) return dropped;  // also an empty tree
  while (true) {
    // The single-ray walk skips a node whose interval starts beyond the closest hit.
    active &= ~finished & ~(leaves.far() < t0);
    const bool live = any(active);
    const KdNode& n = nodes[node];
    if (live && !n.is_leaf()) {
      // The above child is far away in memory: fetch it while the decision is computed.
      __builtin_prefetch(nodes + n.above_child());
      const int axis = n.axis();
      const VFloat split = splat(n.split());
      const VFloat o = p.org[axis], d = p.dir[axis], inv = p.inv[axis];
      const VMask below_first = (o < split) | ((o == split) & (d <= zero));
      const VMask parallel = d == zero;
      const VFloat t_split = (split - o) * inv;
      const VFloat tol = tolerance * (vabs(t_split) + vmax(vabs(split), vabs(o)) * vabs(inv));
      const VMask first_only = (t_split <= zero) | (t_split - tol > t1);
      const VMask second_only = ~first_only & (t_split + tol < t0);
      const VMask split_both = ~parallel & ~first_only & ~second_only;
      // Parallel lanes: the first side, both with the whole interval when in the plane.
      const VMask want_first = active & (parallel | ~second_only);
      const VMask want_second = active & (parallel ? (o == split) : ~first_only);
      const VFloat first_t1 = split_both ? vmin(t1, t_split + tol) : t1;
      const VFloat second_t0 = split_both ? vmax(t0, t_split - tol) : t0;
      VMask want_below = below_first ? want_first : want_second;
      VMask want_above = below_first ? want_second : want_first;
      // Entering an empty leaf changes nothing, so no lane enters one. The below child is the
      // next node in memory, so looking at it costs no cache miss; an empty above child is
      // caught when it is popped.
      if (is_empty_leaf(nodes[node + 1])) want_below = VMask{};
      const VFloat below_t0 = below_first ? t0 : second_t0, below_t1 = below_first ? first_t1 : t1;
      const VFloat above_t0 = below_first ? second_t0 : t0, above_t1 = below_first ? t1 : first_t1;
      // Order: that of the lanes that want both children (of all active lanes if none does).
      const VMask both = want_below & want_above;
      const unsigned both_bits = lane_bits(both), below_bits = lane_bits(below_first);
      const unsigned voters = both_bits ? both_bits : lane_bits(active);
      const bool below_goes_first = 2 * std::popcount(voters & below_bits) >= std::popcount(voters);
      if (kKeepOrder) {
        const VMask wrong_order = both & (below_goes_first ? ~below_first : below_first);
        if (any(wrong_order)) {
          dropped |= wrong_order;
          finished |= wrong_order;
          want_below &= ~wrong_order;
          want_above &= ~wrong_order;
        }
      }
      const std::uint32_t below = node + 1, above = n.above_child();
      const bool go_below = any(want_below), go_above = any(want_above);
      if (go_below && go_above) {
        if (below_goes_first) {
          stack[sp++] = {above_t0, above_t1, want_above, above};
          node = below, active = want_below, t0 = below_t0, t1 = below_t1;
        } else {
          stack[sp++] = {below_t0, below_t1, want_below, below};
          node = above, active = want_above, t0 = above_t0, t1 = above_t1;
        }
        continue;
      }
      if (go_below) {
        node = below, active = want_below, t0 = below_t0, t1 = below_t1;
        continue;
      }
      if (go_above) {
        node = above, active = want_above, t0 = above_t0, t1 = above_t1;
        continue;
      }
    } else if (live && n.triangle_count() != 0) {
      finished |= leaves.visit(node, lane_bits(active));
      if (!any(p.valid & ~finished)) return dropped;  // every lane has its answer
    }
    // Pop the next entry with a lane still to serve and something to test; entries whose
    // lanes have all finished are dropped without loading their node.
    do {
      if (sp == 0) return dropped;
      --sp;
    } while (!any(stack[sp].active & ~finished) || is_empty_leaf(nodes[stack[sp].node]));
    node = stack[sp].node;
    active = stack[sp].active;
    t0 = stack[sp].t0;
    t1 = stack[sp].t1;
  }
}

template <class T, std::size_t... I>
std::array<T, W> make_lanes(std::span<const Ray* const> rays, std::index_sequence<I...>) {
  return {T(*rays[I < rays.size() ? I : 0])...};
}
template <class T>
std::array<T, W> make_lanes(std::span<const Ray* const> rays) {
  return make_lanes<T>(rays, std::make_index_sequence<W>{});
}

// The watertight test (triangle.h) of one triangle against all lanes: the same operations in
// the same order, the per-ray axis permutation done by selects. Lanes whose edge functions are
// exactly zero, or whose t lies within its rounding error of a segment end, take the scalar
// function (its double-precision recomputations) instead.
struct PacketWatertight {
  VFloat org[3];
  VMask kx, ky, kz;
  VFloat sx, sy, sz;
  VFloat tmin;

  // WatertightRay's constructor for all lanes (same comparisons, same divisions).
  PacketWatertight(const PacketRays& p, std::span<const Ray* const> rays) {
    for (int k = 0; k < 3; ++k) org[k] = p.org[k];
    for (int i = 0; i < W; ++i) tmin[i] = rays[i < static_cast<int>(rays.size()) ? i : 0]->tmin;
    const VFloat ax = vabs(p.dir[0]), ay = vabs(p.dir[1]), az = vabs(p.dir[2]);
    const VMask zero{}, one = zero + 1, two = zero + 2;
    kz = ax > ay ? (ax > az ? zero : two) : (ay > az ? one : two);
    kx = kz == two ? zero : kz + 1;
    ky = kx == two ? zero : kx + 1;
    const VFloat dz = pick(p.dir, kz);
    const VMask flip = dz < splat(0.0f);
    const VMask swapped_x = flip ? ky : kx;
    ky = flip ? kx : ky;
    kx = swapped_x;
    sx = pick(p.dir, kx) / dz;
    sy = pick(p.dir, ky) / dz;
    sz = splat(1.0f) / dz;
  }

  static VFloat pick(const VFloat (&v)[3], VMask k) { return k == 0 ? v[0] : (k == 1 ? v[1] : v[2]); }

  // The sheared corners and edge functions of one triangle for all lanes (Sheared and the edge
  // functions of intersect_watertight, the same operations per lane).
  struct Edges {
    VFloat Akx, Bkx, Ckx, Aky, Bky, Cky, Akz, Bkz, Ckz;
    VFloat sa, ta, sb, tb, sc, tc;
    VFloat ax, ay, bx, by, cx, cy;
    VFloat u, v, w;
  };
  [[gnu::always_inline]] Edges edges(const TriangleVertices& tri) const {
    const VFloat A[3] = {splat(tri.a.x) - org[0], splat(tri.a.y) - org[1], splat(tri.a.z) - org[2]};
    const VFloat B[3] = {splat(tri.b.x) - org[0], splat(tri.b.y) - org[1], splat(tri.b.z) - org[2]};
    const VFloat C[3] = {splat(tri.c.x) - org[0], splat(tri.c.y) - org[1], splat(tri.c.z) - org[2]};
    Edges e;
    e.Akz = pick(A, kz), e.Bkz = pick(B, kz), e.Ckz = pick(C, kz);
    e.Akx = pick(A, kx), e.Bkx = pick(B, kx), e.Ckx = pick(C, kx);
    e.Aky = pick(A, ky), e.Bky = pick(B, ky), e.Cky = pick(C, ky);
    e.sa = sx * e.Akz, e.ta = sy * e.Akz, e.sb = sx * e.Bkz, e.tb = sy * e.Bkz, e.sc = sx * e.Ckz, e.tc = sy * e.Ckz;
    e.ax = e.Akx - e.sa, e.ay = e.Aky - e.ta;
    e.bx = e.Bkx - e.sb, e.by = e.Bky - e.tb;
    e.cx = e.Ckx - e.sc, e.cy = e.Cky - e.tc;
    e.u = e.cx * e.by - e.cy * e.bx;
    e.v = e.ax * e.cy - e.ay * e.cx;
    e.w = e.bx * e.ay - e.by * e.ax;
    return e;
  }

  // Hit lanes among `lanes` for t in [tmin, tmax]; t, u, v, err filled for them. `ends`: lanes
  // (-1) whose tmax is their segment's end (intersect_watertight's tmax_is_segment_end).
  [[gnu::noinline]] unsigned test(const TriangleVertices& tri, unsigned lanes, const VFloat& tmax,
                                       const VMask& ends, std::span<const Ray* const> rays, VFloat& t_out,
                                       VFloat& u_out, VFloat& v_out, VFloat& err_out) const {
    const Edges e = edges(tri);
    const VFloat zero = splat(0.0f);
    const unsigned scalar = lanes & lane_bits((e.u == zero) | (e.v == zero) | (e.w == zero));
    const VMask outside =
        ((e.u < zero) | (e.v < zero) | (e.w < zero)) & ((e.u > zero) | (e.v > zero) | (e.w > zero));
    const unsigned candidates = lanes & ~scalar & lane_bits(~outside & (e.u + e.v + e.w != zero));
    if (!(candidates | scalar)) return 0;
    return finish(tri, e, candidates, scalar, tmax, ends, rays, t_out, u_out, v_out, err_out);
  }

  // t, error bounds and decisions for the candidate lanes (the scalar test's operations per
  // lane); the scalar function for lanes with an exactly zero edge function.
  [[gnu::always_inline]] unsigned finish(const TriangleVertices& tri, const Edges& e, unsigned candidates,
                                         unsigned scalar, const VFloat& tmax, const VMask& ends,
                                         std::span<const Ray* const> rays, VFloat& t_out, VFloat& u_out,
                                         VFloat& v_out, VFloat& err_out) const {
    unsigned hits = 0;
    if (candidates) {
      const VFloat det = e.u + e.v + e.w;
      const VFloat az = sz * e.Akz, bz = sz * e.Bkz, cz = sz * e.Ckz;
      const VFloat t_scaled = e.u * az + e.v * bz + e.w * cz;
      const VFloat inv_det = splat(1.0f) / det;
      const VFloat t = t_scaled * inv_det;
      const VFloat err = watertight_t_error(
          vabs(e.Akx) + vabs(e.sa), vabs(e.Bkx) + vabs(e.sb), vabs(e.Ckx) + vabs(e.sc), vabs(e.Aky) + vabs(e.ta),
          vabs(e.Bky) + vabs(e.tb), vabs(e.Cky) + vabs(e.tc), e.ax, e.bx, e.cx, e.ay, e.by, e.cy, az, bz, cz, e.u,
          e.v, e.w, t, inv_det, 0x1p-24f, vabs, vmax);
      // Lanes within rounding of a segment end are decided as the scalar test decides them.
      const VMask near_end = ~(vabs(t - tmin) > err) | (ends & ~(vabs(t - tmax) > err));
      // Lanes whose tmax is a closest hit so far also take hits that may come before it.
      const VMask inside_interval = (t >= tmin) & (ends ? t <= tmax : t - err <= tmax);
      const unsigned near = candidates & lane_bits(near_end);
      hits = candidates & ~near & lane_bits(inside_interval);
      t_out = t;
      err_out = err;
      u_out = e.v * inv_det;
      v_out = e.w * inv_det;
      for_each_lane(near, [&](int i) {
        // Lane copies: clang binds no reference to a vector element.
        float lane_t = t_out[i], lane_err = err_out[i];
        if (watertight_detail::decide(WatertightRay(*rays[i]), tri, rays[i]->tmin, tmax[i], ends[i] != 0, lane_t,
                                      lane_err))
          hits |= 1u << i;
        t_out[i] = lane_t, err_out[i] = lane_err;
      });
    }
    // Exactly zero edge functions: the scalar function (its double-precision edge recomputation).
    for_each_lane(scalar, [&](int i) {
      TriangleHit h;
      if (!intersect_watertight(WatertightRay(*rays[i]), tri, rays[i]->tmin, tmax[i], h, ends[i] != 0)) return;
      hits |= 1u << i;
      t_out[i] = h.t, u_out[i] = h.u, v_out[i] = h.v, err_out[i] = h.err;
    });
    return hits;
  }
};

struct AnyHitLeaves {
  const KdTree& tree;
  std::span<const Ray* const> rays;
  const PacketWatertight& wray;
  VFloat tmax;
  std::array<std::uint32_t, W> occluder;  // per lane, the first triangle that blocked it (kNoHit: none)

  VFloat far() const { return tmax; }
  VMask visit(std::uint32_t node, unsigned lanes) {
    const TriangleVertices* triangles = tree.triangles().data();
    unsigned hit = 0;
    VFloat t, u, v, err;
    for (const std::uint32_t tri : node_triangles(tree, tree.nodes()[node])) {
      const unsigned h = wray.test(triangles[tri], lanes, tmax, VMask{} - 1, rays, t, u, v, err);
      for_each_lane(h, [&](int i) { occluder[i] = tri; });
      hit |= h;
      lanes &= ~h;
      if (!lanes) break;
    }
    VMask m{};
    for_each_lane(hit, [&](int i) { m[i] = -1; });
    return m;
  }
};

struct ClosestHitLeaves {
  const KdTree& tree;
  std::span<const Ray* const> rays;
  const PacketWatertight& wray;
  std::array<ClosestHitState, W>& states;
  VFloat best_t;    // each lane's frontier()
  VMask no_hit{};   // lanes without a hit yet (-1): their best_t is still the segment's end

  VFloat far() const { return best_t; }
  // closest_hit_in_leaf for every lane, triangle by triangle across the lanes: each lane sees
  // its triangles in the same order and with the same best-so-far as alone.
  VMask visit(std::uint32_t node, unsigned lanes) {
    const std::uint32_t leaf = tree.leaf_id(node);
    const Aabbf& cell = tree.leaves()[leaf].cell;
    const TriangleVertices* triangles = tree.triangles().data();
    VFloat t, u, v, err;
    for (const std::uint32_t tri : node_triangles(tree, tree.nodes()[node])) {
      const unsigned hit = wray.test(triangles[tri], lanes, best_t, no_hit, rays, t, u, v, err);
      for_each_lane(hit, [&](int l) {
        if (!states[l].offer(tree, *rays[l], TriangleHit{t[l], u[l], v[l], err[l]}, tri, leaf, cell)) return;
        best_t[l] = states[l].frontier();
        no_hit[l] = 0;
      });
    }
    return VMask{};
  }
};

// The any-hit walk of a packet: each lane's blocking triangle (kNoHit: none).
std::array<std::uint32_t, W> any_hit_packet(const KdTree& tree, std::span<const Ray* const> rays) {
  const PacketRays p = load_packet(tree, rays);
  const PacketWatertight wray(p, rays);
  VFloat tmax = splat(0.0f);
  for (std::size_t i = 0; i < rays.size(); ++i) tmax[i] = rays[i]->tmax;
  std::array<std::uint32_t, W> none;
  none.fill(kNoHit);
  AnyHitLeaves leaves{tree, rays, wray, tmax, none};
  traverse_packet<false>(tree, p, leaves);
  return leaves.occluder;
}

}  // namespace

void occluded_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<std::uint8_t*> blocked) {
  const std::array<std::uint32_t, W> occluder = any_hit_packet(tree, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) *blocked[i] = occluder[i] != kNoHit;
}

void occluders_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<std::uint32_t*> occluders) {
  const std::array<std::uint32_t, W> occluder = any_hit_packet(tree, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) *occluders[i] = occluder[i];
}

void intersect_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<RayHit*> hits) {
  const PacketRays p = load_packet(tree, rays);
  const PacketWatertight wray(p, rays);
  std::array<ClosestHitState, W> states = make_lanes<ClosestHitState>(rays);
  VFloat best_t = splat(0.0f);
  for (int i = 0; i < W; ++i) best_t[i] = states[i].frontier();
  ClosestHitLeaves leaves{tree, rays, wray, states, best_t, VMask{} - 1};
  const unsigned dropped = lane_bits(traverse_packet<true>(tree, p, leaves));
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (dropped & (1u << i)) {
      *hits[i] = intersect_single(tree, *rays[i]);
      continue;
    }
    RayHit& best = states[i].best;
    if (!best.hit()) best.t = rays[i]->tmax;
    *hits[i] = best;
  }
}

namespace {

// Direction bin of a ray: a coarse grid over the direction scaled to the unit cube (its largest
// component +-1). Rays of one bin are close enough in direction to share most of their walk.
constexpr std::uint32_t kBinBits = 15;
constexpr std::uint32_t kUngrouped = 1u << kBinBits;  // after every bin: traced one at a time

std::uint32_t direction_bin(const Ray& ray) {
  const Vec3f& d = ray.dir;
  // Catches NaN and infinite components (and overflow, which only costs grouping).
  if (!std::isfinite(d.x + d.y + d.z)) return kUngrouped;
  const float largest = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  if (!(largest >= 1e-30f)) return kUngrouped;  // keeps 16 / largest finite
  const float scale = 16.0f / largest;
  std::uint32_t bin = 0;
  for (int k = 0; k < 3; ++k) {
    const int q = std::clamp(static_cast<int>(d[k] * scale + 16.0f), 0, 31);
    bin = bin << 5 | static_cast<std::uint32_t>(q);
  }
  return bin;
}

constexpr std::size_t kMinPacketRays = 4;  // smaller groups are cheaper one ray at a time
constexpr std::size_t kChunk = 1024;
constexpr std::uint32_t kIndexBits = 10;
static_assert(kChunk <= (1u << kIndexBits) && kBinBits + 1 + kIndexBits <= 32, "keys are 32-bit");

// Sorts 32-bit keys (bin above the chunk-local index) by their bin with a stable two-pass
// radix sort; the indices were in order, so they stay in order within a bin.
void sort_by_bin(std::uint32_t* keys, std::uint32_t* scratch, std::size_t n) {
  constexpr int kDigitBits = (kBinBits + 2) / 2;
  static_assert(2 * kDigitBits >= kBinBits + 1, "two digits cover the bin and the ungrouped flag");
  for (int pass = 0; pass < 2; ++pass) {
    const int shift = kIndexBits + pass * kDigitBits;
    std::array<std::uint32_t, (1u << kDigitBits) + 1> start{};
    for (std::size_t i = 0; i < n; ++i) ++start[((keys[i] >> shift) & ((1u << kDigitBits) - 1)) + 1];
    for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    for (std::size_t i = 0; i < n; ++i) scratch[start[(keys[i] >> shift) & ((1u << kDigitBits) - 1)]++] = keys[i];
    std::copy(scratch, scratch + n, keys);
  }
}

// Sorts the chunk's rays by direction bin (stable, so image order survives within a bin) and
// calls packet(group) for runs of up to W rays of one bin, single(i) for stragglers.
template <class Packet, class Single>
void for_each_group(std::span<const Ray> rays, std::size_t begin, std::size_t end, Packet&& packet, Single&& single) {
  std::array<std::uint32_t, kChunk> keys, scratch;
  const std::size_t n = end - begin;
  for (std::size_t i = 0; i < n; ++i) keys[i] = direction_bin(rays[begin + i]) << kIndexBits | static_cast<std::uint32_t>(i);
  sort_by_bin(keys.data(), scratch.data(), n);
  const auto ray_index = [&](std::size_t j) { return begin + (keys[j] & ((1u << kIndexBits) - 1)); };
  std::size_t g = 0;
  while (g < n) {
    const std::uint32_t bin = keys[g] >> kIndexBits;
    std::size_t e = g + 1;
    while (e < n && e - g < W && keys[e] >> kIndexBits == bin) ++e;
    if (bin == kUngrouped || e - g < kMinPacketRays) {
      for (std::size_t j = g; j < e; ++j) single(ray_index(j));
    } else {
      std::array<std::size_t, W> idx{};
      for (std::size_t j = g; j < e; ++j) idx[j - g] = ray_index(j);
      packet(std::span<const std::size_t>(idx.data(), e - g));
    }
    g = e;
  }
}

// Groups rays [begin, end) in chunks of kChunk into packets and traces them on this thread:
// `packet(rays, outs)` for a packet, `single(ray)` (the result) for a ray traced alone.
template <class Out, class Packet, class Single>
void trace_range(std::span<const Ray> rays, std::span<Out> out, std::size_t begin, std::size_t end, Packet&& packet,
                 Single&& single) {
  for (std::size_t c = begin; c < end; c += kChunk)
    for_each_group(
        rays, c, std::min(end, c + kChunk),
        [&](std::span<const std::size_t> idx) {
          std::array<const Ray*, W> group{};
          std::array<Out*, W> outs{};
          for (std::size_t j = 0; j < idx.size(); ++j) group[j] = &rays[idx[j]], outs[j] = &out[idx[j]];
          packet(std::span<const Ray* const>(group.data(), idx.size()), std::span<Out*>(outs.data(), idx.size()));
        },
        [&](std::size_t i) { out[i] = single(rays[i]); });
}

void intersect_range(const KdTree& tree, std::span<const Ray> rays, std::span<RayHit> hits, std::size_t begin,
                     std::size_t end) {
  trace_range(
      rays, hits, begin, end, [&](auto group, auto outs) { intersect_packet(tree, group, outs); },
      [&](const Ray& ray) { return intersect_single(tree, ray); });
}

void occluded_range(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint8_t> blocked, std::size_t begin,
                    std::size_t end) {
  trace_range(
      rays, blocked, begin, end, [&](auto group, auto outs) { occluded_packet(tree, group, outs); },
      [&](const Ray& ray) { return std::uint8_t{occluded_single(tree, ray)}; });
}

void occluders_range(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint32_t> occluders,
                     std::size_t begin, std::size_t end) {
  trace_range(
      rays, occluders, begin, end, [&](auto group, auto outs) { occluders_packet(tree, group, outs); },
      [&](const Ray& ray) { return occluder_single(tree, ray); });
}

}  // namespace

void intersect_batch(const KdTree& tree, std::span<const Ray> rays, std::span<RayHit> hits) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kChunk),
                    [&](const auto& r) { intersect_range(tree, rays, hits, r.begin(), r.end()); });
}

void occluded_batch(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint8_t> blocked) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kChunk),
                    [&](const auto& r) { occluded_range(tree, rays, blocked, r.begin(), r.end()); });
}

void intersect_serial(const KdTree& tree, std::span<const Ray> rays, std::span<RayHit> hits) {
  intersect_range(tree, rays, hits, 0, rays.size());
}

void occluded_serial(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint8_t> blocked) {
  occluded_range(tree, rays, blocked, 0, rays.size());
}

void occluders_serial(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint32_t> occluders) {
  occluders_range(tree, rays, occluders, 0, rays.size());
}

}  // namespace lvbrt::kd_detail
