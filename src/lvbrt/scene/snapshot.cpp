#include <algorithm>

#include "lvbrt/scene/scene.h"

namespace lvbrt {
namespace {

Vec3f to_float(const Vec3d& v) { return Vec3f(v); }

// World transforms and visibility of every node at time t (nodes are stored parents-first).
struct NodeStates {
  std::vector<Transform> world;
  std::vector<bool> visible;
};

NodeStates evaluate_nodes(const SceneDescription& d, double t) {
  NodeStates s;
  s.world.resize(d.nodes.size());
  s.visible.resize(d.nodes.size());
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const TransformNode& node = d.nodes[i];
    Transform local = node.fixed;
    bool visible = true;
    if (node.animation != kNoIndex) {
      const Animation& anim = d.animations[node.animation];
      local = anim.matrix(t);
      visible = anim.visible(t);
    }
    if (node.parent != kNoIndex) {
      s.world[i] = s.world[node.parent] * local;
      s.visible[i] = s.visible[node.parent] && visible;
    } else {
      s.world[i] = local;
      s.visible[i] = visible;
    }
  }
  return s;
}

// Appends transformed copies of a mesh's lists and triangles; returns triangles added.
class SceneWriter {
 public:
  explicit SceneWriter(Scene& scene) : scene_(scene) {}

  void add_mesh(const MeshSource& mesh, const Transform& m) {
    const bool mirrored = m.determinant() < 0;
    const std::uint32_t pbase = static_cast<std::uint32_t>(scene_.positions.size());
    const std::uint32_t nbase = static_cast<std::uint32_t>(scene_.normals.size());
    const std::uint32_t tbase = static_cast<std::uint32_t>(scene_.uvs.size());
    for (const Vec3d& p : mesh.positions) scene_.positions.push_back(to_float(m.apply_point(p)));
    for (const Vec3d& n : mesh.normals) scene_.normals.push_back(to_float(normalize(m.apply_normal(n))));
    for (const Vec2d& uv : mesh.uvs) scene_.uvs.push_back({float(uv.x), float(uv.y)});
    begin_mesh(mesh.material, mesh.texture, mesh.loc);
    for (const MeshTriangle& src : mesh.triangles) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        tri.v[k] = pbase + src.v[k];
        tri.n[k] = src.n[k] == kNoIndex ? kNoIndex : nbase + src.n[k];
        tri.t[k] = src.t[k] == kNoIndex ? kNoIndex : tbase + src.t[k];
      }
      push(tri, mirrored);
    }
    end_mesh();
  }

  void add_animated(const AnimatedTriangle& src, const Transform& m, double t) {
    // Linear interpolation between the bracketing keys, clamped at the ends (§3.6).
    const auto& keys = src.keys;
    std::size_t k = 0;
    double s = 0;
    if (t >= keys.back().time) {
      k = keys.size() - 1;
    } else if (t > keys.front().time) {
      while (k + 1 < keys.size() && !(t < keys[k + 1].time)) ++k;
      s = (t - keys[k].time) / (keys[k + 1].time - keys[k].time);
    }
    const auto& a = keys[k];
    const auto& b = keys[std::min(k + 1, keys.size() - 1)];
    Triangle tri;
    bool normals_ok = true;
    for (int c = 0; c < 3; ++c) {
      const Vec3d p = a.position[c] * (1 - s) + b.position[c] * s;
      const Vec3d n = a.normal[c] * (1 - s) + b.normal[c] * s;
      tri.v[c] = static_cast<std::uint32_t>(scene_.positions.size());
      scene_.positions.push_back(to_float(m.apply_point(p)));
      const Vec3d wn = m.apply_normal(n);
      normals_ok = normals_ok && length(wn) > 0;
      tri.n[c] = static_cast<std::uint32_t>(scene_.normals.size());
      scene_.normals.push_back(to_float(normalize(wn)));
    }
    if (!normals_ok) tri.n = {kNoIndex, kNoIndex, kNoIndex};
    begin_mesh(src.material, kNoIndex, src.loc);
    push(tri, m.determinant() < 0);
    end_mesh();
  }

 private:
  void begin_mesh(std::uint32_t material, std::uint32_t texture, const FileLoc& loc) {
    current_ = MeshInfo{material, texture, static_cast<std::uint32_t>(scene_.triangles.size()), 0, loc};
  }

  void push(Triangle tri, bool mirrored) {
    if (mirrored) {  // a mirroring transform flips the winding; restore counter-clockwise
      std::swap(tri.v[1], tri.v[2]);
      std::swap(tri.n[1], tri.n[2]);
      std::swap(tri.t[1], tri.t[2]);
    }
    const Vec3f& a = scene_.positions[tri.v[0]];
    const Vec3f& b = scene_.positions[tri.v[1]];
    const Vec3f& c = scene_.positions[tri.v[2]];
    if (cross(b - a, c - a) == Vec3f{0, 0, 0}) {
      ++scene_.stats.degenerate_dropped;
      return;
    }
    tri.mesh = static_cast<std::uint32_t>(scene_.meshes.size());
    scene_.triangles.push_back(tri);
    ++current_.triangle_count;
  }

  void end_mesh() {
    if (current_.triangle_count > 0) scene_.meshes.push_back(current_);
  }

  Scene& scene_;
  MeshInfo current_;
};

}  // namespace

Aabbf Scene::bounds() const {
  Aabbf box;
  for (const Triangle& tri : triangles)
    for (std::uint32_t v : tri.v) box.extend(positions[v]);
  return box;
}

std::vector<TriangleVertices> Scene::triangle_vertices() const {
  std::vector<TriangleVertices> out;
  out.reserve(triangles.size());
  for (const Triangle& tri : triangles)
    out.push_back({positions[tri.v[0]], positions[tri.v[1]], positions[tri.v[2]]});
  return out;
}

Scene snapshot(const SceneDescription& d, double t) {
  Scene scene;
  scene.source = d.source;
  scene.time = t;
  scene.materials = d.materials;
  scene.textures = d.textures;
  scene.lights = d.lights_at(t);
  scene.camera = d.camera_at(t);
  scene.ambient = d.ambient;
  scene.background = d.background;

  const NodeStates nodes = evaluate_nodes(d, t);
  const auto frame = [&](std::uint32_t node) -> const Transform& {
    static const Transform identity;
    return node == kNoIndex ? identity : nodes.world[node];
  };
  const auto visible = [&](std::uint32_t node) { return node == kNoIndex || nodes.visible[node]; };

  std::size_t vertex_count = 0, triangle_count = 0;
  for (const MeshSource& m : d.meshes) {
    vertex_count += m.positions.size();
    triangle_count += m.triangles.size();
  }
  scene.positions.reserve(vertex_count + 3 * d.animated_triangles.size());
  scene.triangles.reserve(triangle_count + d.animated_triangles.size());

  SceneWriter writer(scene);
  for (const MeshSource& m : d.meshes) {
    if (!visible(m.node)) {
      scene.stats.hidden_triangles += m.triangles.size();
      continue;
    }
    writer.add_mesh(m, frame(m.node));
  }
  for (const AnimatedTriangle& tri : d.animated_triangles) {
    if (!visible(tri.node)) {
      ++scene.stats.hidden_triangles;
      continue;
    }
    writer.add_animated(tri, frame(tri.node), t);
  }
  return scene;
}

}  // namespace lvbrt
