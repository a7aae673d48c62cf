// Golden images: small renders of builtin:city, builtin:cornell and kitchen compared with the
// PNGs under tests/data/golden (PSNR >= 40 dB, which absorbs Debug/Release rounding
// differences). LVBRT_UPDATE_GOLDEN=1 rewrites them instead (scripts/update-golden.sh).

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "lvbrt/io/image_reader.h"
#include "render_support.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

bool updating() {
  const char* env = std::getenv("LVBRT_UPDATE_GOLDEN");
  return env && std::string(env) == "1";
}

void check_golden(const std::string& spec, int width, int height, const std::string& name) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, width, height);
  RenderOptions options;  // defaults: 1 spp, max depth 5
  const Image8 image = to_srgb8(render(p.scene, p.kdtree, options).image);
  const std::filesystem::path golden = testing::test_data("golden/" + name + ".png");
  if (updating()) {
    write_png(golden, image);
    std::printf("  wrote %s\n", golden.string().c_str());
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing: run scripts/update-golden.sh";
  const Texture expected = read_texture(golden, name);
  ASSERT_EQ(expected.width, width);
  ASSERT_EQ(expected.height, height);
  const Image8 reference{expected.width, expected.height, expected.rgb};
  const double db = psnr(image, reference);
  std::printf("  %s: PSNR %.1f dB against %s\n", spec.c_str(), db, golden.filename().string().c_str());
  EXPECT_GE(db, 40.0) << spec << " differs from " << golden;
  if (db < 40.0) write_png(std::filesystem::temp_directory_path() / (name + ".actual.png"), image);
}

TEST(Golden, City) { check_golden("builtin:city", 160, 90, "city_160x90"); }

TEST(Golden, Cornell) { check_golden("builtin:cornell", 128, 128, "cornell_128x128"); }

TEST(Golden, KitchenLowRes) {
  LVBRT_REQUIRE_SCENE(kitchen, "bart/kitchen/kitchen.aff");
  check_golden(kitchen.string(), 160, 90, "kitchen_160x90");
}

}  // namespace
}  // namespace lvbrt
