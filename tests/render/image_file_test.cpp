// HDR output: OpenEXR (half and float) and PFM hold the linear values the renderer computed,
// read back here with OpenEXR itself and a PFM parser; PNG applies the exposure.

#include "lvbrt/render/image_file.h"

#include <gtest/gtest.h>

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "lvbrt/base/error.h"

namespace lvbrt {
namespace {

// A small image with values across half's range, a negative, and non-finite values.
Image sample_image() {
  Image img(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) img.at(x, y) = Rgb{0.1f * float(x + 1), 0.37f * float(y), float(x * y) * 3.5f};
  img.at(4, 2) = Rgb{1e-3f, 1234.5f, -0.25f};
  img.at(0, 1) = Rgb{std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e6f};
  return img;
}

class MemoryIStream : public Imf::IStream {
 public:
  explicit MemoryIStream(const std::vector<std::uint8_t>& bytes) : Imf::IStream("memory"), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (position_ + static_cast<std::uint64_t>(n) > bytes_.size()) throw std::runtime_error("read past the end");
    std::memcpy(c, bytes_.data() + position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::uint64_t>(n);
    return position_ < bytes_.size();
  }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t position) override { position_ = position; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::uint64_t position_ = 0;
};

// Reads R, G, B as floats, whatever the file's pixel type.
Image read_exr(const std::vector<std::uint8_t>& bytes, Imf::PixelType* type) {
  MemoryIStream stream(bytes);
  Imf::InputFile file(stream);
  const Imath::Box2i window = file.header().dataWindow();
  const int w = window.max.x - window.min.x + 1, h = window.max.y - window.min.y + 1;
  *type = file.header().channels().findChannel("R")->type;
  Image out(w, h);
  std::vector<float> planes(3 * static_cast<std::size_t>(w) * h);
  Imf::FrameBuffer frame;
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k)
    frame.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.data() + k * std::size_t(w) * h),
                                      sizeof(float), sizeof(float) * std::size_t(w)));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  for (std::size_t i = 0; i < out.pixels.size(); ++i)
    out.pixels[i] = Rgb{planes[i], planes[out.pixels.size() + i], planes[2 * out.pixels.size() + i]};
  return out;
}

float expected(float v) { return std::isfinite(v) ? v : 0.0f; }

TEST(ImageFile, FloatExrHoldsTheExactValues) {
  const Image img = sample_image();
  Imf::PixelType type{};
  const Image back = read_exr(encode_exr(img, ExrPixel::kFloat), &type);
  EXPECT_EQ(type, Imf::FLOAT);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    EXPECT_EQ(back.pixels[i].r, expected(img.pixels[i].r)) << i;
    EXPECT_EQ(back.pixels[i].g, expected(img.pixels[i].g)) << i;
    EXPECT_EQ(back.pixels[i].b, expected(img.pixels[i].b)) << i;
  }
}

TEST(ImageFile, HalfExrRoundsToHalfPrecisionAndClampsAtItsMaximum) {
  const Image img = sample_image();
  Imf::PixelType type{};
  const Image back = read_exr(encode_exr(img, ExrPixel::kHalf), &type);
  EXPECT_EQ(type, Imf::HALF);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const float in[3] = {img.pixels[i].r, img.pixels[i].g, img.pixels[i].b};
    const float out[3] = {back.pixels[i].r, back.pixels[i].g, back.pixels[i].b};
    for (int k = 0; k < 3; ++k) {
      const float want = std::min(expected(in[k]), 65504.0f);
      EXPECT_NEAR(out[k], want, std::abs(want) * 1e-3f + 1e-7f) << i << " " << k;  // 11-bit mantissa
      EXPECT_TRUE(std::isfinite(out[k]));
    }
  }
}

TEST(ImageFile, PfmHoldsFloatsBottomRowFirst) {
  const Image img = sample_image();
  const std::vector<std::uint8_t> bytes = encode_pfm(img);
  const std::string header = "PF\n5 3\n-1.0\n";
  ASSERT_EQ(std::string(bytes.begin(), bytes.begin() + header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + img.pixels.size() * 12);
  for (int row = 0; row < 3; ++row)
    for (int x = 0; x < 5; ++x) {
      float v[3];
      std::memcpy(v, bytes.data() + header.size() + (std::size_t(row) * 5 + x) * 12, 12);  // little-endian host
      const Rgb& p = img.at(x, 2 - row);
      EXPECT_EQ(v[0], expected(p.r));
      EXPECT_EQ(v[1], expected(p.g));
      EXPECT_EQ(v[2], expected(p.b));
    }
}

TEST(ImageFile, FormatsComeFromTheExtension) {
  EXPECT_EQ(image_format_of("a.png"), ImageFormat::kPng);
  EXPECT_EQ(image_format_of("dir.x/A.EXR"), ImageFormat::kExr);
  EXPECT_EQ(image_format_of("a.pfm"), ImageFormat::kPfm);
  EXPECT_EQ(image_format_of("-"), ImageFormat::kPng);
  EXPECT_THROW(image_format_of("a.jpg"), InputError);
  EXPECT_THROW(image_format_of("noextension"), InputError);
}

TEST(ImageFile, ExposureScalesBeforeTheSrgbCurve) {
  Image img(1, 1);
  img.at(0, 0) = Rgb{0.1f, 0.2f, 0.4f};
  const Image8 plain = to_srgb8(img, 0), bright = to_srgb8(img, 1);
  Image doubled(1, 1);
  doubled.at(0, 0) = Rgb{0.2f, 0.4f, 0.8f};
  EXPECT_EQ(bright.rgb, to_srgb8(doubled).rgb);
  EXPECT_EQ(plain.rgb, to_srgb8(img).rgb);
}

}  // namespace
}  // namespace lvbrt
