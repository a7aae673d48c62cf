#pragma once
// The image file formats `lvbrt render` writes, chosen by the output's extension: PNG (8-bit
// sRGB, with an exposure), and for the linear values themselves OpenEXR (half or float) and
// PFM (float).

#include <cstdint>
#include <filesystem>
#include <vector>

#include "lvbrt/render/image.h"

namespace lvbrt {

enum class ImageFormat { kPng, kExr, kPfm };
enum class ExrPixel { kHalf, kFloat };

/// The format `path` names by its extension (any case): .png, .exr, .pfm; "-" (standard
/// output) is PNG. Throws InputError naming the path and the supported extensions otherwise.
ImageFormat image_format_of(const std::filesystem::path& path);
const char* to_string(ImageFormat format);

/// How a rendered image becomes a file.
struct ImageEncoding {
  ImageFormat format = ImageFormat::kPng;
  ExrPixel exr_pixel = ExrPixel::kHalf;
  /// PNG only: linear values are scaled by 2^exposure before the sRGB curve.
  double exposure = 0;
};

/// The PNG's 8-bit image: `image` scaled by 2^exposure, then to_srgb8().
Image8 to_srgb8(const Image& image, double exposure);

/// A scanline OpenEXR file's bytes (R, G, B; ZIP compression; Rec. 709 primaries, which are
/// sRGB's). Non-finite values are written as 0; half pixels clamp at the largest half, 65504.
std::vector<std::uint8_t> encode_exr(const Image& image, ExrPixel pixel);

/// A PFM file's bytes ("PF", little-endian floats, rows bottom to top as the format has them).
std::vector<std::uint8_t> encode_pfm(const Image& image);

/// The file's bytes for `image` in `encoding`.
std::vector<std::uint8_t> encode_image(const Image& image, const ImageEncoding& encoding);

/// Bytes per pixel an encoding needs in memory while it runs (the encoded data and its
/// buffers), for the frame-size check before a render.
double encoding_bytes_per_pixel(const ImageEncoding& encoding);

}  // namespace lvbrt
