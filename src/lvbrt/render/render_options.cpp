#include "lvbrt/render/render_options.h"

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
  // splitmix64 with a fixed seed: the same jitter on every machine.
  std::uint64_t state = 0x6c7662727472656eULL;
  const auto uniform = [&] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);  // [0, 1)
  };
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
