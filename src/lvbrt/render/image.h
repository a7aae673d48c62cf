#pragma once
// The renderer's frame buffer (linear RGB floats) and its 8-bit sRGB encoding.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "lvbrt/scene/color.h"

namespace lvbrt {

/// Linear RGB image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;  ///< width * height

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h) {}
  Rgb& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

/// 8-bit RGB, rows top to bottom (what PNG files hold).
struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
};

/// The sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1].
float srgb_encode(float linear);
/// Its inverse on an 8-bit code (a table lookup).
float srgb_decode(std::uint8_t code);

/// Clamps to [0, 1], applies the sRGB curve and rounds to 8 bits. Non-finite values become 0.
Image8 to_srgb8(const Image& image);

/// `image` as an 8-bit RGB PNG file's bytes (stb_image_write). Throws std::runtime_error
/// for an empty image.
std::vector<std::uint8_t> encode_png(const Image8& image);

/// Writes encode_png(image) through an OutputFile (base/output_file.h): OutputError naming the
/// file when it cannot be written.
void write_png(const std::filesystem::path& path, const Image8& image);

/// Peak signal-to-noise ratio of two equally sized 8-bit images over all channels, in dB
/// (+infinity when identical). Throws std::invalid_argument for different sizes.
double psnr(const Image8& a, const Image8& b);

}  // namespace lvbrt
