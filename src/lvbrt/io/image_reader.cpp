#include "lvbrt/io/image_reader.h"

#include <charconv>
#include <cstring>
#include <memory>

#include <stb_image.h>

#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"

namespace lvbrt {
namespace {

// Scans the whitespace- and comment-separated header fields of a PPM file.
class PpmScanner {
 public:
  PpmScanner(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(FileLoc{path_, line_}, message);
  }

  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else {
        return;
      }
    }
  }

  long read_int(const char* what) {
    skip_space_and_comments();
    long value = 0;
    const char* first = bytes_.data() + pos_;
    const char* last = bytes_.data() + bytes_.size();
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr == first) {
      if (pos_ >= bytes_.size()) fail(std::string("unexpected end of file, expected ") + what);
      fail(std::string("expected ") + what);
    }
    pos_ = static_cast<std::size_t>(ptr - bytes_.data());
    return value;
  }

  std::size_t pos() const { return pos_; }
  void set_pos(std::size_t p) { pos_ = p; }
  int line() const { return line_; }

 private:
  std::string_view bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

Texture parse_ppm(std::string_view bytes, const std::string& path) {
  PpmScanner scan(bytes, path);
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '6' && bytes[1] != '3'))
    scan.fail("not a PPM image (expected magic 'P6' or 'P3')");
  const bool binary = bytes[1] == '6';
  scan.set_pos(2);
  const long width = scan.read_int("the image width");
  const long height = scan.read_int("the image height");
  const long maxval = scan.read_int("the maximum colour value");
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    scan.fail("invalid image size " + std::to_string(width) + "x" + std::to_string(height));
  if (binary && maxval != 255)
    scan.fail("unsupported maximum colour value " + std::to_string(maxval) + " (P6 needs 255)");
  if (!binary && (maxval < 1 || maxval > 65535))
    scan.fail("invalid maximum colour value " + std::to_string(maxval));

  Texture tex;
  tex.path = path;
  tex.width = static_cast<int>(width);
  tex.height = static_cast<int>(height);
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  if (binary) {
    // Exactly one whitespace byte separates maxval from the pixels.
    const std::size_t start = scan.pos() + 1;
    if (start > bytes.size() || bytes.size() - start < count)
      scan.fail("too little pixel data: expected " + std::to_string(count) + " bytes, found " +
                std::to_string(start > bytes.size() ? 0 : bytes.size() - start));
    tex.rgb.assign(bytes.begin() + static_cast<std::ptrdiff_t>(start),
                   bytes.begin() + static_cast<std::ptrdiff_t>(start + count));
    return tex;
  }
  if (count > bytes.size())  // every ASCII sample needs at least two bytes
    scan.fail("too little pixel data for " + std::to_string(width) + "x" + std::to_string(height));
  tex.rgb.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const long v = scan.read_int("a pixel value");
    if (v < 0 || v > maxval) scan.fail("pixel value " + std::to_string(v) + " out of range");
    tex.rgb[i] = static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
  }
  return tex;
}

Texture read_texture(const std::filesystem::path& path, const std::string& name) {
  const std::string bytes = read_file_bytes(path);
  Texture tex;
  // Anything that looks like a Netpbm file goes to the PPM parser, which names what it rejects.
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7') {
    tex = parse_ppm(bytes, path.string());
  } else {
    int w = 0, h = 0, channels = 0;
    std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> pixels(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                              static_cast<int>(bytes.size()), &w, &h, &channels, 3),
        &stbi_image_free);
    if (!pixels)
      throw InputError(FileLoc{path.string(), 0},
                       std::string("cannot decode image: ") + stbi_failure_reason());
    tex.width = w;
    tex.height = h;
    tex.rgb.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * h * 3);
  }
  tex.path = path.string();
  tex.name = name;
  return tex;
}

}  // namespace lvbrt
