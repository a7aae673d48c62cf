#include "lvbrt/render/render_options.h"

#include "lvbrt/base/splitmix64.h"

#include <cstdint>
#include <stdexcept>

namespace lvbrt {

std::vector<Vec2f> sample_pattern(int spp) {
  if (spp < 1) throw std::invalid_argument("sample_pattern: spp must be positive");
  if (spp == 1) return {{0.5f, 0.5f}};
  int rows = 1;
  for (int r = 1; r * r <= spp; ++r)
    if (spp % r == 0) rows = r;
  const int cols = spp / rows;
  // A fixed seed: the same jitter on every machine.
  SplitMix64 rng(0x6c7662727472656eULL);
  const auto uniform = [&] { return rng.uniform(); };
  std::vector<Vec2f> out;
  out.reserve(spp);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const float jx = uniform(), jy = uniform();
      out.push_back({(i + jx) / cols, (j + jy) / rows});
    }
  return out;
}

}  // namespace lvbrt
