#pragma once
// What a loader produces: the scene independent of time. Geometry stays in the local frame
// of its transform node; `snapshot()` (snapshot.h) evaluates animation at a time t and
// flattens everything into a world-space Scene.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lvbrt/base/error.h"
#include "lvbrt/geometry/transform.h"
#include "lvbrt/geometry/vec.h"
#include "lvbrt/scene/animation.h"
#include "lvbrt/scene/camera.h"
#include "lvbrt/scene/color.h"
#include "lvbrt/scene/light.h"
#include "lvbrt/scene/material.h"
#include "lvbrt/scene/texture.h"

namespace lvbrt {

inline constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

/// One `xs` (fixed) or `x name` (animated) block. Nodes are stored parents-first.
struct TransformNode {
  std::uint32_t parent = kNoIndex;  ///< kNoIndex: child of the world frame
  Transform fixed;                  ///< `xs`: T·R·S; identity for `x`
  std::string animation_name;       ///< `x name`: the `k` block that animates it
  std::uint32_t animation = kNoIndex;  ///< index into animations, resolved after parsing
  FileLoc loc;
};

/// Corner indices of one triangle into its mesh's lists; n and t are kNoIndex when absent.
struct MeshTriangle {
  std::array<std::uint32_t, 3> v{};
  std::array<std::uint32_t, 3> n{kNoIndex, kNoIndex, kNoIndex};
  std::array<std::uint32_t, 3> t{kNoIndex, kNoIndex, kNoIndex};
};

/// A triangle mesh in the local frame of `node` (every primitive becomes one).
struct MeshSource {
  std::uint32_t node = kNoIndex;
  std::uint32_t material = 0;
  std::uint32_t texture = kNoIndex;
  FileLoc loc;  ///< the command that produced it
  std::vector<Vec3d> positions;
  std::vector<Vec3d> normals;  ///< unit length, or zero where the file gave a zero normal
  std::vector<Vec2d> uvs;
  std::vector<MeshTriangle> triangles;
};

/// `tpa`: a triangle whose corners are linearly interpolated between keys (§3.6).
struct AnimatedTriangle {
  struct Key {
    double time = 0;
    std::array<Vec3d, 3> position;
    std::array<Vec3d, 3> normal;
  };
  std::uint32_t node = kNoIndex;
  std::uint32_t material = 0;
  FileLoc loc;
  std::vector<Key> keys;  ///< increasing times, at least one
};

/// `a start end frames`.
struct FrameRange {
  double start = 0, end = 0;
  int frames = 1;
  /// Time of frame i: start + i·(end − start)/(frames − 1).
  double frame_time(int i) const {
    return frames <= 1 ? start : start + i * (end - start) / (frames - 1);
  }
};

/// Counts gathered while loading.
struct LoadStats {
  std::uint64_t triangles_in_files = 0;  ///< before dropping zero-area ones
  std::uint64_t zero_area_dropped = 0;   ///< exactly zero cross product in local coordinates
  std::uint64_t files_read = 0;          ///< distinct files
  std::uint64_t includes_expanded = 0;
  double load_seconds = 0;
};

struct SceneDescription {
  std::string source;  ///< path or builtin name
  Camera camera;
  bool has_view = false;  ///< false for mesh-only files until a camera is framed
  std::uint32_t camera_animation = kNoIndex;  ///< the `k camera` block, if any
  Rgb background{0, 0, 0};
  Rgb ambient{1, 1, 1};
  std::vector<Material> materials;
  std::vector<std::shared_ptr<const Texture>> textures;
  struct LightSource {
    PointLight light;
    std::uint32_t animation = kNoIndex;  ///< `la name` with a `k name`: translation only
    FileLoc loc;
  };
  std::vector<LightSource> lights;
  std::vector<TransformNode> nodes;
  std::vector<MeshSource> meshes;
  std::vector<AnimatedTriangle> animated_triangles;
  std::vector<Animation> animations;
  std::optional<FrameRange> frame_range;
  LoadStats stats;

  /// Index of the animation with this name, or kNoIndex.
  std::uint32_t find_animation(const std::string& name) const;
  /// Camera at time t: the `camera` animation if present (§5.4), else the `v` block.
  Camera camera_at(double t) const;
  /// Light positions at time t (§6: an animated light's spline value is its position).
  std::vector<PointLight> lights_at(double t) const;
  /// Triangle count of the static snapshot geometry (meshes + animated triangles).
  std::uint64_t triangle_count() const;
};

}  // namespace lvbrt

namespace lvbrt {
class Diagnostics;

/// True when the cross product of the edges is exactly zero (coincident or collinear corners).
/// The corners are first rounded to float, the precision the files were written for and the
/// snapshot keeps, so that triangles whose decimal corners are collinear count as zero-area.
inline bool is_zero_area(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d fa{Vec3f(a)}, fb{Vec3f(b)}, fc{Vec3f(c)};
  return cross(fb - fa, fc - fa) == Vec3d{0, 0, 0};
}

/// Appends `tri` to `mesh`, counting it in stats.triangles_in_files; a zero-area triangle is
/// dropped instead, counted in stats.zero_area_dropped and warned about at mesh.loc.
void add_triangle(MeshSource& mesh, const MeshTriangle& tri, LoadStats& stats,
                  Diagnostics& diagnostics);

}  // namespace lvbrt
