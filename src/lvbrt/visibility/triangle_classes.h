#pragma once
// Per-triangle visibility classes (issue 20): for every triangle and light, whether each part
// of the triangle is LIT (no shadow ray from it can be blocked), SHADOWED (every one is
// blocked by one occluder) or TEST (trace the ray). A TEST part is split 1-to-4 at its edge
// midpoints and the parts classified again, down to a depth limit; at render time the hit's
// barycentrics pick the part. Both answers that skip a ray are proven with margins that
// cover the renderer's rounding (shadow_shaft.h), so culling with the classes gives the same
// answers, and the same image, as tracing every shadow ray.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

enum class ShadowClass : std::uint8_t { kLit = 0, kShadowed = 1, kTest = 2 };
const char* to_string(ShadowClass c);

struct ClassOptions {
  int max_depth = 5;                     ///< subdivision levels below the triangle (0: whole triangles only; 5 from the depth curve, docs/lvb.md)
  double min_edge = 0;                   ///< parts whose longest edge is shorter are not split (world units)
  std::size_t max_bytes = std::size_t{1} << 30;  ///< subdivision stops where the table would grow past this
  friend bool operator==(const ClassOptions&, const ClassOptions&) = default;
};

/// One step of the descent from a part to the child holding barycentrics (u, v) (weights of
/// the part's corners b and c): returns the child (0-2: the corner a, b, c part, 3: the
/// middle) and rewrites (u, v) into its coordinates. Exact in double (scalings by 2 and
/// Sterbenz subtractions), so the chosen part's closed region holds the point.
inline int descend_to_child(double& u, double& v) {
  if (u >= 0.5) {
    u = 2 * u - 1, v = 2 * v;
    return 1;
  }
  if (v >= 0.5) {
    u = 2 * u, v = 2 * v - 1;
    return 2;
  }
  if (u + v <= 0.5) {
    u = 2 * u, v = 2 * v;
    return 0;
  }
  u = 1 - 2 * u, v = 1 - 2 * v;
  return 3;
}

/// The corners (in the triangle's barycentric (u, v)) of child k of the part with corners p,
/// in descend_to_child's numbering.
std::array<std::array<double, 2>, 3> child_corners(const std::array<std::array<double, 2>, 3>& p, int k);

/// The classes of every (triangle, light) pair: one 32-bit entry per pair, light-major; an
/// entry is a class or the index of a block of four child entries (corner a, b, c, middle).
class ClassTable {
 public:
  ClassTable() = default;
  ClassTable(std::size_t triangles, std::size_t lights, std::vector<std::uint32_t> roots,
             std::vector<std::uint32_t> nodes);

  /// The class of the part holding barycentrics (u, v) (weights of corners b and c).
  ShadowClass lookup(std::uint32_t triangle, std::uint32_t light, float u, float v) const;

  std::size_t triangle_count() const { return triangles_; }
  std::size_t light_count() const { return lights_; }
  std::size_t memory_bytes() const { return (roots_.size() + nodes_.size()) * sizeof(std::uint32_t); }
  const std::vector<std::uint32_t>& roots() const { return roots_; }
  const std::vector<std::uint32_t>& nodes() const { return nodes_; }

  // Entry encoding: the low two bits are the class, or kSplit with the child block's index above.
  static constexpr std::uint32_t kSplit = 3;
  static bool is_split(std::uint32_t e) { return (e & 3u) == kSplit; }
  static ShadowClass class_of(std::uint32_t e) { return static_cast<ShadowClass>(e & 3u); }
  static std::uint32_t block_of(std::uint32_t e) { return e >> 2; }

  friend bool operator==(const ClassTable&, const ClassTable&) = default;

 private:
  std::size_t triangles_ = 0, lights_ = 0;
  std::vector<std::uint32_t> roots_;  // [light * triangles + triangle]
  std::vector<std::uint32_t> nodes_;  // blocks of four entries
};

/// Per light: the shares of triangle area in each class (triangles whose lit side faces the
/// light and can be decided; the light's back sides are never asked), and part counts.
struct LightClassStats {
  double area_lit = 0, area_shadowed = 0, area_test = 0;  ///< world-space area
  std::uint64_t parts_lit = 0, parts_shadowed = 0, parts_test = 0;  ///< classified parts (before merging)
  std::uint64_t splits = 0;  ///< parts stored as four children
  std::uint64_t merged = 0;  ///< parts whose four children all had one class (stored whole)
  std::uint64_t candidates = 0;  ///< triangles tested against shafts (work measure)
};

struct ClassResult {
  ClassTable table;
  std::vector<LightClassStats> lights;
  double seconds = 0;
  bool budget_reached = false;  ///< max_bytes stopped some subdivision
};

/// Called now and then, from any worker thread, with the triangles classified so far (for
/// every light) and all of them.
using ClassProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Classifies every triangle of `tree` for every light (positions as the renderer rounds them).
/// Multithreaded (TBB); the result is independent of the thread count.
ClassResult compute_triangle_classes(const KdTree& tree, std::span<const Vec3f> lights, const ClassOptions& options,
                                     const ClassProgress& progress = {});

}  // namespace lvbrt
