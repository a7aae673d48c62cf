#include "lvbrt/render/texture_sampler.h"

#include <cmath>

#include "lvbrt/render/image.h"

namespace lvbrt {
namespace {

// Index in [0, n) of the integer i under repeat addressing.
int wrap(long long i, int n) {
  const long long m = i % n;
  return static_cast<int>(m < 0 ? m + n : m);
}

Rgb texel(const Texture& t, int x, int y) {
  const std::uint8_t* p = &t.rgb[(static_cast<std::size_t>(y) * t.width + x) * 3];
  return {srgb_decode(p[0]), srgb_decode(p[1]), srgb_decode(p[2])};
}

}  // namespace

Rgb sample_texture(const Texture& texture, Vec2f uv) {
  if (texture.width <= 0 || texture.height <= 0 ||
      texture.rgb.size() < static_cast<std::size_t>(texture.width) * texture.height * 3)
    return {1, 1, 1};
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return texel(texture, 0, 0);
  const double row = kTextureVZeroAtBottom ? 1.0 - double(uv.y) : double(uv.y);
  // Continuous texel coordinates with texel centres at integers (+0.5 offsets removed).
  const double x = double(uv.x) * texture.width - 0.5;
  const double y = row * texture.height - 0.5;
  // Reduce first so that huge coordinates do not overflow the integer conversion.
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  const long long ix = static_cast<long long>(std::fmod(fx, double(texture.width)));
  const long long iy = static_cast<long long>(std::fmod(fy, double(texture.height)));
  const int x0 = wrap(ix, texture.width), x1 = wrap(ix + 1, texture.width);
  const int y0 = wrap(iy, texture.height), y1 = wrap(iy + 1, texture.height);
  const Rgb top = texel(texture, x0, y0) * (1 - ax) + texel(texture, x1, y0) * ax;
  const Rgb bottom = texel(texture, x0, y1) * (1 - ax) + texel(texture, x1, y1) * ax;
  return top * (1 - ay) + bottom * ay;
}

}  // namespace lvbrt
