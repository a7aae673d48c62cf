#pragma once
// Texture lookup: bilinear filtering between texel centres, repeat (wrap) addressing, 8-bit
// sRGB texels decoded to linear RGB.

#include "lvbrt/geometry/vec.h"
#include "lvbrt/scene/color.h"
#include "lvbrt/scene/texture.h"

namespace lvbrt {

/// The one switch for the vertical texture convention (aff-format.md §8): true puts v = 0 at
/// the bottom row of the image (row from top = (1 - v)·H), false at the top row (row = v·H).
inline constexpr bool kTextureVZeroAtBottom = true;

/// Linear RGB of `texture` at (u, v), bilinear and wrapped in both directions. A texture
/// without texels gives white (so it does not change the material).
Rgb sample_texture(const Texture& texture, Vec2f uv);

}  // namespace lvbrt
