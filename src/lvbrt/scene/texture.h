#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lvbrt {

/// An 8-bit RGB image used as a texture; rows are stored top to bottom.
/// Loaded once per file and shared (by pointer) between all surfaces that use it.
struct Texture {
  std::string name;  ///< the name the scene used (e.g. "floor.ppm")
  std::string path;  ///< the file it was loaded from
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes
};

}  // namespace lvbrt
