// Golden images: small renders of builtin:city, builtin:cornell and kitchen compared with the
// PNGs under tests/data/golden at PSNR >= 60 dB. The renderer is deterministic and the build
// contracts no multiply-adds, so Release and Debug renders equal the files bit for bit today;
// 60 dB leaves room for a few codes of rounding and not for a changed shading term (a halved
// Phong exponent takes kitchen to 41 dB). On a mismatch the render and an amplified
// difference picture are written to $LVBRT_GOLDEN_OUT (default: the temporary folder).
// LVBRT_UPDATE_GOLDEN=1 rewrites the files instead, and writes the difference picture of each
// changed one first (scripts/update-golden.sh).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <string>

#include "lvbrt/io/image_reader.h"
#include "render_support.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

constexpr double kGoldenPsnrDb = 60.0;

bool updating() {
  const char* env = std::getenv("LVBRT_UPDATE_GOLDEN");
  return env && std::string(env) == "1";
}

std::filesystem::path output_dir() {
  const char* env = std::getenv("LVBRT_GOLDEN_OUT");
  std::filesystem::path dir = env && *env ? std::filesystem::path(env) : std::filesystem::temp_directory_path();
  std::filesystem::create_directories(dir);
  return dir;
}

// |a - b| per channel times 16, so a difference of one code shows as 16 (dark grey) and a
// changed surface stands out; black where the images agree.
Image8 amplified_difference(const Image8& a, const Image8& b) {
  Image8 d{a.width, a.height, std::vector<std::uint8_t>(a.rgb.size())};
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    d.rgb[i] = static_cast<std::uint8_t>(std::min(255, 16 * std::abs(int(a.rgb[i]) - int(b.rgb[i]))));
  return d;
}

std::size_t differing_pixels(const Image8& a, const Image8& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    n += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  return n;
}

void check_golden(const std::string& spec, int width, int height, const std::string& name) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, width, height);
  RenderOptions options;  // defaults: 1 spp, max depth 5
  const Image8 image = to_srgb8(render(p.scene, p.kdtree, options).image);
  const std::filesystem::path golden = testing::test_data("golden/" + name + ".png");
  const bool exists = std::filesystem::exists(golden);
  std::optional<Image8> reference;
  if (exists) {
    const Texture expected = read_texture(golden, name);
    reference = Image8{expected.width, expected.height, expected.rgb};
  }
  if (updating()) {
    if (reference && reference->width == width && reference->height == height && reference->rgb != image.rgb) {
      const std::filesystem::path diff = output_dir() / (name + ".diff.png");
      write_png(diff, amplified_difference(image, *reference));
      std::printf("  %s changes: PSNR %.1f dB to the old file, %zu pixels differ; difference x16: %s\n",
                  name.c_str(), psnr(image, *reference), differing_pixels(image, *reference), diff.string().c_str());
    }
    write_png(golden, image);
    std::printf("  wrote %s\n", golden.string().c_str());
    return;
  }
  ASSERT_TRUE(exists) << golden << " missing: run scripts/update-golden.sh";
  ASSERT_EQ(reference->width, width);
  ASSERT_EQ(reference->height, height);
  const double db = psnr(image, *reference);
  std::printf("  %s: PSNR %.1f dB against %s, %zu pixels differ\n", spec.c_str(), db,
              golden.filename().string().c_str(), differing_pixels(image, *reference));
  EXPECT_GE(db, kGoldenPsnrDb) << spec << " differs from " << golden;
  if (db < kGoldenPsnrDb) {
    const std::filesystem::path dir = output_dir();
    write_png(dir / (name + ".actual.png"), image);
    write_png(dir / (name + ".diff.png"), amplified_difference(image, *reference));
    std::printf("  wrote %s and %s\n", (dir / (name + ".actual.png")).string().c_str(),
                (dir / (name + ".diff.png")).string().c_str());
  }
}

TEST(Golden, City) { check_golden("builtin:city", 160, 90, "city_160x90"); }

TEST(Golden, Cornell) { check_golden("builtin:cornell", 128, 128, "cornell_128x128"); }

TEST(Golden, KitchenLowRes) {
  LVBRT_REQUIRE_SCENE(kitchen, "bart/kitchen/kitchen.aff");
  check_golden(kitchen.string(), 160, 90, "kitchen_160x90");
}

}  // namespace
}  // namespace lvbrt
