#include "lvbrt/scene/tessellate.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lvbrt {
namespace {

std::uint32_t push_vertex(MeshSource& mesh, const Vec3d& p, const Vec3d& n) {
  mesh.positions.push_back(p);
  mesh.normals.push_back(n);
  return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

void push_triangle(MeshSource& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                   bool with_normals) {
  MeshTriangle tri;
  tri.v = {a, b, c};
  if (with_normals) tri.n = {a, b, c};
  mesh.triangles.push_back(tri);
}

// Two orthonormal vectors perpendicular to the unit vector w.
void basis(const Vec3d& w, Vec3d& u, Vec3d& v) {
  Vec3d helper = std::abs(w.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  u = normalize(cross(helper, w));
  v = cross(w, u);
}

}  // namespace

// Position and normal lists stay index-aligned in these generators, so a triangle uses the
// same index for both; meshes built by other commands must not be mixed in (callers pass a
// fresh MeshSource per primitive).

void append_sphere(MeshSource& mesh, const Vec3d& center, double radius, int segments) {
  const int slices = std::max(segments, 3);
  const int stacks = std::max(segments / 2, 2);
  const bool inside = radius < 0;
  const double r = std::abs(radius);
  const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int i = 0; i <= stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;  // from +y down to -y
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * std::numbers::pi * j / slices;
      Vec3d n{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
      push_vertex(mesh, center + n * r, inside ? -n : n);
    }
  }
  const auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * (slices + 1) + j); };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      // Outward CCW: a (upper), b (lower), c (lower next), d (upper next).
      if (inside) {
        if (i != 0) push_triangle(mesh, a, d, c, true);
        if (i != stacks - 1) push_triangle(mesh, a, c, b, true);
      } else {
        if (i != 0) push_triangle(mesh, a, b, d, true);
        if (i != stacks - 1) push_triangle(mesh, d, b, c, true);
      }
    }
}

void append_cone(MeshSource& mesh, const Vec3d& base, double base_r, const Vec3d& apex,
                 double apex_r, int segments) {
  const int slices = std::max(segments, 3);
  const bool inside = base_r < 0;
  const double r0 = std::abs(base_r), r1 = std::abs(apex_r);
  const Vec3d axis = apex - base;
  const double height = length(axis);
  const Vec3d w = axis / height;
  Vec3d u, v;
  basis(w, u, v);
  // The surface normal tilts along the axis by the slope of the radius.
  const double slope = (r0 - r1) / height;
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= slices; ++j) {
    const double phi = 2 * std::numbers::pi * j / slices;
    const Vec3d radial = u * std::cos(phi) + v * std::sin(phi);
    Vec3d n = normalize(radial + w * slope);
    if (inside) n = -n;
    push_vertex(mesh, base + radial * r0, n);
    push_vertex(mesh, apex + radial * r1, n);
  }
  for (int j = 0; j < slices; ++j) {
    std::uint32_t b0 = first + 2 * j, a0 = b0 + 1, b1 = b0 + 2, a1 = b0 + 3;
    // Counter-clockwise seen from outside (u, v, w right-handed).
    if (inside) {
      push_triangle(mesh, b0, a0, b1, true);
      push_triangle(mesh, b1, a0, a1, true);
    } else {
      push_triangle(mesh, b0, b1, a0, true);
      push_triangle(mesh, a0, b1, a1, true);
    }
  }
}

void append_box(MeshSource& mesh, const Vec3d& lo, const Vec3d& hi) {
  const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int i = 0; i < 8; ++i)
    mesh.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  // Each face as a quad (a, b, c, d) counter-clockwise seen from outside.
  static constexpr std::uint32_t kFaces[6][4] = {
      {0, 4, 6, 2}, {1, 3, 7, 5},   // -x, +x
      {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
      {0, 2, 3, 1}, {4, 5, 7, 6}};  // -z, +z
  for (const auto& f : kFaces) {
    push_triangle(mesh, base + f[0], base + f[1], base + f[2], false);
    push_triangle(mesh, base + f[0], base + f[2], base + f[3], false);
  }
}

void append_polygon(MeshSource& mesh, std::span<const Vec3d> vertices,
                    std::span<const Vec3d> normals) {
  const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
  const std::uint32_t nbase = static_cast<std::uint32_t>(mesh.normals.size());
  mesh.positions.insert(mesh.positions.end(), vertices.begin(), vertices.end());
  mesh.normals.insert(mesh.normals.end(), normals.begin(), normals.end());
  const bool with_normals = !normals.empty();
  for (std::uint32_t k = 1; k + 1 < vertices.size(); ++k) {
    MeshTriangle tri;
    tri.v = {base, base + k, base + k + 1};
    if (with_normals) tri.n = {nbase, nbase + k, nbase + k + 1};
    mesh.triangles.push_back(tri);
  }
}

}  // namespace lvbrt
