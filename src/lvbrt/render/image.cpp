#include "lvbrt/render/image.h"

#include <stb_image_write.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lvbrt/base/output_file.h"

namespace lvbrt {

float srgb_encode(float linear) {
  if (!(linear > 0.0f)) return 0.0f;  // also NaN
  if (linear >= 1.0f) return 1.0f;
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float srgb_decode(std::uint8_t code) {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table[code];
}

Image8 to_srgb8(const Image& image) {
  // Built at full size (a resize() here trips a false -Wnull-dereference in g++ 12).
  Image8 out{image.width, image.height, std::vector<std::uint8_t>(image.pixels.size() * 3)};
  const auto code = [](float v) {
    return static_cast<std::uint8_t>(std::lround(srgb_encode(std::isfinite(v) ? v : 0.0f) * 255.0f));
  };
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    out.rgb[3 * i + 0] = code(image.pixels[i].r);
    out.rgb[3 * i + 1] = code(image.pixels[i].g);
    out.rgb[3 * i + 2] = code(image.pixels[i].b);
  }
  return out;
}

std::vector<std::uint8_t> encode_png(const Image8& image) {
  std::vector<std::uint8_t> bytes;
  const auto append = [](void* context, void* data, int size) {
    auto& out = *static_cast<std::vector<std::uint8_t>*>(context);
    const auto* p = static_cast<const std::uint8_t*>(data);
    out.insert(out.end(), p, p + size);
  };
  if (image.width <= 0 || image.height <= 0 ||
      !stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
    throw std::runtime_error("cannot encode a " + std::to_string(image.width) + "x" + std::to_string(image.height) + " PNG");
  return bytes;
}

void write_png(const std::filesystem::path& path, const Image8& image) { write_output_file(path, encode_png(image)); }

double psnr(const Image8& a, const Image8& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size())
    throw std::invalid_argument("psnr: images differ in size");
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = double(a.rgb[i]) - double(b.rgb[i]);
    sum += d * d;
  }
  if (sum == 0) return std::numeric_limits<double>::infinity();
  const double mse = sum / double(a.rgb.size());
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace lvbrt
