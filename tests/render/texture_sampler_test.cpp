// Texture lookup: texel centres, the v = 0 at the bottom convention, wrapping, bilinear blend.

#include <gtest/gtest.h>

#include "lvbrt/render/image.h"
#include "lvbrt/render/texture_sampler.h"

namespace lvbrt {
namespace {

// 2x2: top row red, green; bottom row blue, white (rows top to bottom, as stored).
Texture quad() {
  Texture t;
  t.width = 2;
  t.height = 2;
  t.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  return t;
}

void expect_rgb(const Rgb& c, float r, float g, float b, float tol = 1e-5f) {
  EXPECT_NEAR(c.r, r, tol);
  EXPECT_NEAR(c.g, g, tol);
  EXPECT_NEAR(c.b, b, tol);
}

TEST(TextureSampler, TexelCentresAndVerticalConvention) {
  static_assert(kTextureVZeroAtBottom, "tests below assume v = 0 at the bottom row");
  const Texture t = quad();
  expect_rgb(sample_texture(t, {0.25f, 0.75f}), 1, 0, 0);  // top left
  expect_rgb(sample_texture(t, {0.75f, 0.75f}), 0, 1, 0);  // top right
  expect_rgb(sample_texture(t, {0.25f, 0.25f}), 0, 0, 1);  // bottom left: v small is the bottom
  expect_rgb(sample_texture(t, {0.75f, 0.25f}), 1, 1, 1);
}

TEST(TextureSampler, WrapsInBothDirections) {
  const Texture t = quad();
  for (const Vec2f uv : {Vec2f{0.3f, 0.6f}, Vec2f{0.9f, 0.1f}}) {
    const Rgb a = sample_texture(t, uv);
    for (const Vec2f shift : {Vec2f{1, 0}, Vec2f{-3, 2}, Vec2f{7, -5}}) {
      const Rgb b = sample_texture(t, {uv.x + shift.x, uv.y + shift.y});
      expect_rgb(b, a.r, a.g, a.b, 1e-4f);
    }
  }
  // Between the last and the first column the blend wraps around: u = 0 mixes both columns.
  expect_rgb(sample_texture(t, {0.0f, 0.75f}), 0.5f, 0.5f, 0);
}

TEST(TextureSampler, BilinearBetweenTexels) {
  const Texture t = quad();
  expect_rgb(sample_texture(t, {0.5f, 0.5f}), 0.5f, 0.5f, 0.5f);   // all four equally
  expect_rgb(sample_texture(t, {0.5f, 0.75f}), 0.5f, 0.5f, 0.0f);  // between red and green
  expect_rgb(sample_texture(t, {0.375f, 0.75f}), 0.75f, 0.25f, 0.0f);
}

TEST(TextureSampler, DecodesSrgbAndSurvivesOddInput) {
  Texture t;
  t.width = t.height = 1;
  t.rgb = {128, 128, 128};
  EXPECT_NEAR(sample_texture(t, {0.5f, 0.5f}).r, 0.2158605f, 1e-6f);
  expect_rgb(sample_texture(Texture{}, {0.5f, 0.5f}), 1, 1, 1);  // empty: white
  const Rgb c = sample_texture(quad(), {1e30f, -1e30f});
  EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
  const Rgb n = sample_texture(quad(), {std::nanf(""), 0.5f});
  EXPECT_TRUE(std::isfinite(n.r));
}

}  // namespace
}  // namespace lvbrt
