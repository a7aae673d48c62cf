#pragma once
// Where shadow tests of one light were culled: a per-pixel tally of the outcomes of that
// light's tests at primary hits, and the tinted picture made from it (`render
// --lvb-debug-light K`). The renderer fills the tally when RenderOptions::light_map names a
// light; every culled test is then also traced in full, so wrong culls are known.

#include <cstdint>
#include <span>

#include "lvbrt/render/image.h"

namespace lvbrt {

/// Outcomes of one light's shadow tests over the samples of one pixel (primary hits only).
struct LightTestTally {
  std::uint16_t facing_away = 0;     ///< light behind the surface: no test needed
  std::uint16_t traced_lit = 0;      ///< shadow ray traced, unoccluded
  std::uint16_t traced_blocked = 0;  ///< shadow ray traced, occluded
  std::uint16_t culled_lit = 0;      ///< answered lit without a full ray, and truly unoccluded
  std::uint16_t culled_blocked = 0;  ///< answered occluded without a full ray (exact mode's leaf test), truly occluded
  std::uint16_t culled_wrong = 0;    ///< answered without a full ray, and the full ray disagrees

  std::uint32_t culled() const { return std::uint32_t(culled_lit) + culled_blocked + culled_wrong; }
  std::uint32_t traced() const { return std::uint32_t(traced_lit) + traced_blocked; }
  LightTestTally& operator+=(const LightTestTally& o);
};

/// Totals over an image's tallies.
struct LightTestTotals {
  std::uint64_t tests = 0, culled = 0, wrong = 0;
  std::uint64_t pixels_culled = 0;  ///< pixels with at least one culled test
};
LightTestTotals light_test_totals(std::span<const LightTestTally> map);

/// The rendered image in grey, tinted by the pixel's shares of tests by outcome: decided lit
/// (culled, truly unoccluded) green, decided shadowed blue, decided wrongly red, traced amber;
/// pixels without tests (or only facing away) stay grey. `map` has one tally per pixel.
Image8 light_test_map_image(const Image8& rendered, std::span<const LightTestTally> map);

}  // namespace lvbrt
