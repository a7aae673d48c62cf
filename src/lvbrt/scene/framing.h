#pragma once
// Defaults for mesh-only files (PLY, OBJ), which carry no camera and no lights.

#include "lvbrt/geometry/aabb.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Box of all static mesh vertices in world space (nodes' fixed transforms applied).
Aabbd static_bounds(const SceneDescription& scene);

/// A camera looking at the centre of `bounds` from the front (+z), slightly above and to the
/// right, far enough that the bounding sphere fits the vertical field of view.
Camera frame_bounds(const Aabbd& bounds, int width = 1920, int height = 1080, double fov_y_deg = 40);

/// Three-light rig around `bounds` as seen from `camera`: key (upper left of the camera),
/// fill (right, dimmer) and rim (behind the object, above).
std::vector<PointLight> default_light_rig(const Aabbd& bounds, const Camera& camera);

}  // namespace lvbrt
