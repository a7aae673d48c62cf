#include "lvbrt/render/light_test_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lvbrt {

LightTestTally& LightTestTally::operator+=(const LightTestTally& o) {
  facing_away += o.facing_away;
  traced_lit += o.traced_lit;
  traced_blocked += o.traced_blocked;
  culled_lit += o.culled_lit;
  culled_blocked += o.culled_blocked;
  culled_wrong += o.culled_wrong;
  return *this;
}

LightTestTotals light_test_totals(std::span<const LightTestTally> map) {
  LightTestTotals t;
  for (const LightTestTally& p : map) {
    t.tests += p.facing_away + p.traced() + p.culled();
    t.culled += p.culled();
    t.wrong += p.culled_wrong;
    t.pixels_culled += p.culled() > 0;
  }
  return t;
}

Image8 light_test_map_image(const Image8& rendered, std::span<const LightTestTally> map) {
  const std::size_t pixels = static_cast<std::size_t>(rendered.width) * rendered.height;
  if (map.size() != pixels) throw std::invalid_argument("light_test_map_image: one tally per pixel expected");
  Image8 out = rendered;
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* c = &rendered.rgb[3 * i];
    // Dimmed grey keeps the scene readable under the tint.
    const float grey = 0.6f * (0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]);
    const LightTestTally& p = map[i];
    const float tests = float(p.facing_away + p.traced() + p.culled());
    // Shares of the pixel's tests by outcome, each with its tint: decided lit green, decided
    // shadowed blue, decided wrongly red, traced amber; tests facing away leave the grey.
    const float share[4] = {float(p.culled_lit), float(p.culled_blocked), float(p.culled_wrong), float(p.traced())};
    constexpr float tint[4][3] = {{0, 255, 0}, {40, 90, 255}, {255, 0, 0}, {255, 160, 0}};
    float tinted = 0, rgb[3] = {0, 0, 0};
    for (int o = 0; o < 4; ++o) {
      const float w = tests > 0 ? 0.7f * share[o] / tests : 0.0f;
      tinted += w;
      for (int k = 0; k < 3; ++k) rgb[k] += w * tint[o][k];
    }
    for (float& x : rgb) x += grey * (1.0f - tinted);
    for (int k = 0; k < 3; ++k) out.rgb[3 * i + k] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[k], 0.0f, 255.0f)));
  }
  return out;
}

}  // namespace lvbrt
