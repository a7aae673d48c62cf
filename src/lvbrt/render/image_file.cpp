#include "lvbrt/render/image_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "lvbrt/base/error.h"

namespace lvbrt {
namespace {

// OpenEXR writes through a seekable stream (it fills in the line offsets last): this one
// keeps the file in memory, so that the CLI writes it through an OutputFile like any output.
class MemoryStream : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    const auto end = static_cast<std::size_t>(position_) + static_cast<std::size_t>(n);
    if (end > bytes.size()) bytes.resize(end);
    std::memcpy(bytes.data() + position_, c, static_cast<std::size_t>(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t position) override { position_ = position; }

  std::vector<std::uint8_t> bytes;

 private:
  uint64_t position_ = 0;
};

float finite_or_zero(float v) { return std::isfinite(v) ? v : 0.0f; }

}  // namespace

ImageFormat image_format_of(const std::filesystem::path& path) {
  if (path == "-") return ImageFormat::kPng;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".exr") return ImageFormat::kExr;
  if (ext == ".pfm") return ImageFormat::kPfm;
  throw InputError(FileLoc{path.string(), 0}, "unknown image format " + quote_text(ext.empty() ? "(none)" : ext) +
                                                  " (supported: .png, .exr, .pfm)");
}

const char* to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPng: return "PNG";
    case ImageFormat::kExr: return "OpenEXR";
    case ImageFormat::kPfm: return "PFM";
  }
  return "?";
}

Image8 to_srgb8(const Image& image, double exposure) {
  if (exposure == 0) return to_srgb8(image);
  Image scaled = image;
  const auto scale = static_cast<float>(std::exp2(exposure));
  for (Rgb& p : scaled.pixels) p = Rgb{p.r * scale, p.g * scale, p.b * scale};
  return to_srgb8(scaled);
}

std::vector<std::uint8_t> encode_exr(const Image& image, ExrPixel pixel) {
  if (image.width <= 0 || image.height <= 0) throw std::runtime_error("cannot encode an empty OpenEXR image");
  const auto n = image.pixels.size();
  const bool half = pixel == ExrPixel::kHalf;
  // Planar channels: R, G, B each width x height.
  std::vector<float> floats;
  std::vector<::half> halves;
  if (half)
    halves.resize(3 * n);
  else
    floats.resize(3 * n);
  constexpr float kHalfMax = 65504.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const Rgb& p = image.pixels[i];
    const float c[3] = {finite_or_zero(p.r), finite_or_zero(p.g), finite_or_zero(p.b)};
    for (int k = 0; k < 3; ++k) {
      if (half)
        halves[k * n + i] = ::half(std::clamp(c[k], -kHalfMax, kHalfMax));
      else
        floats[k * n + i] = c[k];
    }
  }
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
  const std::size_t size = half ? sizeof(::half) : sizeof(float);
  Imf::FrameBuffer frame;
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k) {
    header.channels().insert(names[k], Imf::Channel(type));
    char* base = half ? reinterpret_cast<char*>(halves.data() + k * n) : reinterpret_cast<char*>(floats.data() + k * n);
    frame.insert(names[k], Imf::Slice(type, base, size, size * static_cast<std::size_t>(image.width)));
  }
  MemoryStream stream;
  try {
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("OpenEXR: ") + e.what());
  }
  return std::move(stream.bytes);
}

std::vector<std::uint8_t> encode_pfm(const Image& image) {
  if (image.width <= 0 || image.height <= 0) throw std::runtime_error("cannot encode an empty PFM image");
  const std::string header = "PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.reserve(header.size() + image.pixels.size() * 12);
  const auto put = [&](float v) {
    auto bits = std::bit_cast<std::uint32_t>(finite_or_zero(v));
    for (int b = 0; b < 4; ++b, bits >>= 8) out.push_back(static_cast<std::uint8_t>(bits & 0xff));  // little-endian
  };
  for (int y = image.height - 1; y >= 0; --y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb& p = image.at(x, y);
      put(p.r);
      put(p.g);
      put(p.b);
    }
  return out;
}

std::vector<std::uint8_t> encode_image(const Image& image, const ImageEncoding& encoding) {
  switch (encoding.format) {
    case ImageFormat::kPng: return encode_png(to_srgb8(image, encoding.exposure));
    case ImageFormat::kExr: return encode_exr(image, encoding.exr_pixel);
    case ImageFormat::kPfm: return encode_pfm(image);
  }
  throw std::logic_error("encode_image: unknown format");
}

double encoding_bytes_per_pixel(const ImageEncoding& encoding) {
  switch (encoding.format) {
    case ImageFormat::kPng: return 3 + 2 * 3.1;  // the 8-bit image, stb's filtered rows and zlib output
    case ImageFormat::kExr: return 2 * (encoding.exr_pixel == ExrPixel::kHalf ? 6 : 12);  // planes, file
    case ImageFormat::kPfm: return 12;
  }
  return 12;
}

}  // namespace lvbrt
