// sRGB encoding, PNG output (read back with the texture reader), PSNR, the sample pattern.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "lvbrt/io/image_reader.h"
#include "lvbrt/render/image.h"
#include "lvbrt/render/render_options.h"

namespace lvbrt {
namespace {

TEST(Image, SrgbCurve) {
  EXPECT_EQ(srgb_encode(0), 0);
  EXPECT_EQ(srgb_encode(1), 1);
  EXPECT_EQ(srgb_encode(7), 1);
  EXPECT_EQ(srgb_encode(-1), 0);
  EXPECT_EQ(srgb_encode(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_NEAR(srgb_encode(0.2158605f), 128 / 255.0f, 1e-5f);
  for (int i = 0; i < 256; ++i)
    EXPECT_EQ(std::lround(srgb_encode(srgb_decode(static_cast<std::uint8_t>(i))) * 255), i);
}

TEST(Image, PngRoundTripAndPsnr) {
  Image img(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) img.at(x, y) = {x / 4.0f, y / 2.0f, 0.5f};
  img.at(0, 0) = {std::numeric_limits<float>::infinity(), -1, std::nanf("")};
  const Image8 a = to_srgb8(img);
  EXPECT_EQ(a.rgb[0], 0);  // non-finite and negative become black
  EXPECT_EQ(a.rgb[3 * 4], 255);
  const auto path = std::filesystem::temp_directory_path() / "lvbrt_image_test.png";
  write_png(path, a);
  const Texture back = read_texture(path, "t");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, a.rgb);
  std::filesystem::remove(path);

  EXPECT_TRUE(std::isinf(psnr(a, a)));
  Image8 b = a;
  b.rgb[7] = static_cast<std::uint8_t>(b.rgb[7] ^ 1);  // one code off by one
  EXPECT_NEAR(psnr(a, b), 10 * std::log10(255.0 * 255.0 * 45), 1e-9);
  EXPECT_THROW(psnr(a, Image8{1, 1, {0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", a), std::runtime_error);
}

TEST(SamplePattern, StratifiedAndFixed) {
  EXPECT_EQ(sample_pattern(1), (std::vector<Vec2f>{{0.5f, 0.5f}}));
  for (const int spp : {2, 4, 6, 9, 16, 7}) {
    const std::vector<Vec2f> p = sample_pattern(spp);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(spp));
    int rows = 1;
    for (int r = 1; r * r <= spp; ++r)
      if (spp % r == 0) rows = r;
    const int cols = spp / rows;
    std::set<std::pair<int, int>> cells;
    for (const Vec2f& s : p) {
      EXPECT_GE(s.x, 0.0f);
      EXPECT_LT(s.x, 1.0f);
      EXPECT_GE(s.y, 0.0f);
      EXPECT_LT(s.y, 1.0f);
      cells.insert({static_cast<int>(s.x * cols), static_cast<int>(s.y * rows)});
    }
    EXPECT_EQ(cells.size(), static_cast<std::size_t>(spp)) << "one sample per stratum, spp " << spp;
    EXPECT_EQ(sample_pattern(spp), p);  // deterministic
  }
  EXPECT_THROW(sample_pattern(0), std::invalid_argument);
}

}  // namespace
}  // namespace lvbrt
