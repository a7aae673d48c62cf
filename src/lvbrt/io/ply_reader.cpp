// PLY reader: a line-based header parser and one record loop, templated on an ASCII and a
// binary source. Counts from the header are only trusted as far as the remaining bytes can
// hold them, so a hostile header can neither make us allocate much nor loop for long.

#include "lvbrt/io/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_set>
#include <vector>

#include "lvbrt/base/file_bytes.h"
#include "lvbrt/base/parse_number.h"
#include "lvbrt/io/text_lines.h"

namespace lvbrt {
namespace {

enum class Format { ascii, binary_little_endian, binary_big_endian };
enum class Type : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct TypeName {
  std::string_view name;
  Type type;
};
constexpr std::array<TypeName, 16> kTypeNames{{
    {"char", Type::int8},     {"int8", Type::int8},       {"uchar", Type::uint8},
    {"uint8", Type::uint8},   {"short", Type::int16},     {"int16", Type::int16},
    {"ushort", Type::uint16}, {"uint16", Type::uint16},   {"int", Type::int32},
    {"int32", Type::int32},   {"uint", Type::uint32},     {"uint32", Type::uint32},
    {"float", Type::float32}, {"float32", Type::float32}, {"double", Type::float64},
    {"float64", Type::float64}}};

constexpr std::size_t type_size(Type t) {
  constexpr std::array<std::size_t, 8> sizes{1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<std::size_t>(t)];
}
constexpr bool is_integer(Type t) { return t < Type::float32; }

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

struct Property {
  std::string name;
  Type type = Type::float32;  // the item type of a list
  bool is_list = false;
  Type count_type = Type::uint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int line = 0;  // header line, for errors about the declaration
  std::vector<Property> properties;

  std::size_t find(std::string_view prop) const {  // kNone when absent
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == prop) return i;
    return kNone;
  }
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
  int end_line = 0;
};

// Tokens may hold any byte; messages show at most 40 of them, escaped (base/error.h).
std::string quote(std::string_view s) { return quote_text(s, 40); }

std::string number_text(double d) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), d);
  return std::string(buf.data(), res.ptr);
}

constexpr bool is_space(char c) { return is_blank(c) || c == '\n'; }

[[noreturn]] void fail_at(const std::string& file, int line, const std::string& message) {
  throw InputError(FileLoc{file, line}, message);
}

// True when all of `token` is one number of type T.
template <class T>
bool parse_whole(std::string_view token, T& value) {
  const char* last = token.data() + token.size();
  const auto res = std::from_chars(token.data(), last, value);
  return res.ec == std::errc{} && res.ptr == last;
}

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  Header parse() {
    std::vector<std::string_view> tok;
    bool have_format = false;
    while (true) {
      if (pos_ >= bytes_.size()) {
        if (line_ == 0) fail_at(file_, 1, "missing 'ply' magic");
        fail("missing end_header");
      }
      split_blanks(next_line(bytes_, pos_), tok);  // a trailing '\r' is a blank: CRLF works
      ++line_;
      if (line_ == 1) {
        if (!bytes_.starts_with("ply") || tok.size() != 1 || tok[0] != "ply")
          fail("missing 'ply' magic");
        continue;
      }
      if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
      const std::string_view key = tok[0];
      if (key == "format") {
        if (have_format) fail("duplicate format line");
        parse_format(tok);
        have_format = true;
        continue;
      }
      if (!have_format) fail("missing format line");
      if (key == "element") {
        parse_element(tok);
      } else if (key == "property") {
        parse_property(tok);
      } else if (key == "end_header") {
        if (tok.size() != 1) fail("bad end_header line");
        header_.data_offset = pos_;
        header_.end_line = line_;
        return std::move(header_);
      } else {
        fail("unknown header keyword " + quote(key));
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { fail_at(file_, line_, message); }

  void parse_format(const std::vector<std::string_view>& tok) {
    if (tok.size() != 3) fail("bad format line: expected 'format TYPE 1.0'");
    constexpr std::array<std::string_view, 3> names{"ascii", "binary_little_endian",
                                                    "binary_big_endian"};
    const auto it = std::find(names.begin(), names.end(), tok[1]);
    if (it == names.end()) fail("unknown format " + quote(tok[1]));
    header_.format = static_cast<Format>(it - names.begin());
    double version = 0;
    if (!parse_whole(tok[2], version) || version != 1.0)
      fail("unsupported ply version " + quote(tok[2]));
  }

  void parse_element(const std::vector<std::string_view>& tok) {
    if (tok.size() != 3) fail("bad element line: expected 'element NAME COUNT'");
    std::uint64_t count = 0;
    if (!parse_whole(tok[2], count)) fail("bad element count " + quote(tok[2]));
    if (!element_names_.insert(tok[1]).second) fail("duplicate element " + quote(tok[1]));
    header_.elements.push_back(Element{std::string(tok[1]), count, line_, {}});
    property_names_.clear();
  }

  void parse_property(const std::vector<std::string_view>& tok) {
    if (header_.elements.empty()) fail("property before any element");
    Element& element = header_.elements.back();
    Property prop;
    if (tok.size() >= 2 && tok[1] == "list") {
      if (tok.size() != 5)
        fail("bad property line: expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
      prop.is_list = true;
      prop.count_type = type_of(tok[2]);
      prop.type = type_of(tok[3]);
      prop.name = tok[4];
      if (!is_integer(prop.count_type))
        fail("list count type must be an integer type, got " + quote(tok[2]));
    } else {
      if (tok.size() != 3) fail("bad property line: expected 'property TYPE NAME'");
      prop.type = type_of(tok[1]);
      prop.name = tok[2];
    }
    // A set, not Element::find: a header of 100,000 properties must stay linear.
    if (!property_names_.insert(tok.back()).second)
      fail("duplicate property " + quote(prop.name) + " in element " + quote(element.name));
    element.properties.push_back(std::move(prop));
  }

  Type type_of(std::string_view name) const {
    for (const TypeName& t : kTypeNames)
      if (t.name == name) return t.type;
    fail("unknown property type " + quote(name));
  }

  std::string_view bytes_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 0;
  Header header_;
  std::unordered_set<std::string_view> element_names_, property_names_;
};

// What the mesh takes from the header: which element and property feeds what.
struct Layout {
  std::size_t vertex = kNone, face = kNone;  // element indices
  std::vector<std::size_t> vertex_slot;  // per vertex property: 0-2 xyz, 3-5 normal, 6-7 uv
  bool normals = false, uvs = false;
  std::size_t face_list = kNone;  // the vertex_indices property of the face element
};

Layout plan(const Header& header, const std::string& file) {
  const auto fail = [&](int line, const std::string& m) { fail_at(file, line, m); };
  Layout lay;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    if (header.elements[i].name == "vertex") lay.vertex = i;
    if (header.elements[i].name == "face") lay.face = i;
  }
  if (lay.vertex == kNone) fail(header.end_line, "missing element 'vertex'");
  const Element& v = header.elements[lay.vertex];
  if (v.count >= kNoIndex) fail(v.line, "too many vertices (" + std::to_string(v.count) + ")");
  lay.vertex_slot.assign(v.properties.size(), kNone);
  const auto use = [&](std::string_view name, std::size_t slot) {
    const std::size_t k = v.find(name);
    if (k == kNone) return false;
    if (v.properties[k].is_list)
      fail(v.line, "vertex property " + quote(name) + " must not be a list");
    lay.vertex_slot[k] = slot;
    return true;
  };
  const std::array<std::string_view, 3> xyz{"x", "y", "z"};
  for (std::size_t s = 0; s < 3; ++s)
    if (!use(xyz[s], s)) fail(v.line, "missing vertex property " + quote(xyz[s]));
  const int normals = int{use("nx", 3)} + int{use("ny", 4)} + int{use("nz", 5)};
  if (normals != 0 && normals != 3) fail(v.line, "vertex normals need all of nx, ny, nz");
  lay.normals = normals == 3;
  using Pair = std::array<std::string_view, 2>;
  for (const Pair& uv : {Pair{"u", "v"}, Pair{"s", "t"}, Pair{"texture_u", "texture_v"},
                         Pair{"texture_s", "texture_t"}}) {
    const bool has_u = v.find(uv[0]) != kNone, has_v = v.find(uv[1]) != kNone;
    if (has_u != has_v)
      fail(v.line, "texture coordinates need both " + quote(uv[0]) + " and " + quote(uv[1]));
    if (has_u && !lay.uvs) lay.uvs = use(uv[0], 6) && use(uv[1], 7);
  }
  if (lay.face != kNone) {
    const Element& f = header.elements[lay.face];
    std::size_t k = f.find("vertex_indices");
    if (k == kNone) k = f.find("vertex_index");
    if (k == kNone) fail_at(file, f.line, "missing face list property 'vertex_indices'");
    const Property& p = f.properties[k];
    if (!p.is_list) fail(f.line, "face property " + quote(p.name) + " must be a list");
    if (!is_integer(p.type))
      fail(f.line, "face list " + quote(p.name) + " must have an integer item type");
    lay.face_list = k;
  }
  return lay;
}

// The record being read, for error messages.
struct Where {
  const std::string& file;
  const Element* element = nullptr;
  std::uint64_t index = 0;

  [[noreturn]] void eof() const {
    throw InputError(FileLoc{file, 0}, "unexpected end of file in element " +
                                           quote(element->name) + " (read " +
                                           std::to_string(index) + " of " +
                                           std::to_string(element->count) + ")");
  }
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(FileLoc{file, line},
                     what + " in element " + quote(element->name) + " " + std::to_string(index));
  }
};

// The bytes after the header, consumed front to back.
class Cursor {
 public:
  Cursor(std::string_view data, Where& where)
      : p_(data.data()), end_(data.data() + data.size()), where_(where) {}
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 protected:
  const char* p_;
  const char* end_;
  Where& where_;
};

// One record per line; values separated by blanks, parsed with from_chars.
class AsciiSource : public Cursor {
 public:
  static constexpr bool kBinary = false;
  AsciiSource(std::string_view data, int line, Where& where) : Cursor(data, where), line_(line) {}

  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const { where_.fail(line_, what); }

  // Records start on a fresh line; blank lines between them are tolerated.
  void begin_record() {
    while (p_ != end_ && is_space(*p_)) line_ += *p_++ == '\n';
    if (p_ == end_) where_.eof();
  }
  void end_record() {
    skip_blanks();
    if (p_ != end_ && *p_ != '\n') fail("too many values");
  }
  double read(Type) {
    skip_blanks();
    if (p_ == end_) where_.eof();
    if (*p_ == '\n') fail("too few values");
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_)) ++p_;
    return parse(start, p_);
  }
  void check_list(std::uint64_t, Type) {}  // items are bounded by the line anyway
  bool skip_fixed(const Element&) { return false; }

 private:
  void skip_blanks() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
  }
  double parse(const char* first, const char* last) const {
    const std::string_view token(first, static_cast<std::size_t>(last - first));
    double value = 0;
    switch (parse_double(token, value)) {
      case NumberStatus::kOk: break;
      case NumberStatus::kNotANumber: fail("bad number " + quote(token));
      case NumberStatus::kOutOfRange: fail("number out of range " + quote(token));
      case NumberStatus::kNonFinite: fail("non-finite value " + quote(token));
    }
    return value;
  }

  int line_;
};

template <class T>
double load(const char* p, bool swap) {
  std::array<unsigned char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) std::reverse(b.begin(), b.end());
  return static_cast<double>(std::bit_cast<T>(b));
}

// Indexed by Type.
constexpr std::array<double (*)(const char*, bool), 8> kLoaders{
    load<std::int8_t>,  load<std::uint8_t>,  load<std::int16_t>, load<std::uint16_t>,
    load<std::int32_t>, load<std::uint32_t>, load<float>,        load<double>};

class BinarySource : public Cursor {
 public:
  static constexpr bool kBinary = true;
  BinarySource(std::string_view data, bool big_endian, Where& where)
      : Cursor(data, where), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  int line() const { return 0; }
  [[noreturn]] void fail(const std::string& what) const { where_.fail(0, what); }
  void begin_record() {}
  void end_record() {}

  double read(Type type) {
    const std::size_t n = type_size(type);
    if (remaining() < n) where_.eof();
    const double v = kLoaders[static_cast<std::size_t>(type)](p_, swap_);
    p_ += n;
    return v;
  }
  // A list cannot hold more items than the bytes left.
  void check_list(std::uint64_t count, Type item) {
    if (count > remaining() / type_size(item)) where_.eof();
  }
  // Records without lists all have one size: skipping the element is a bounds check.
  bool skip_fixed(const Element& e) {
    std::size_t size = 0;
    for (const Property& p : e.properties) {
      if (p.is_list) return false;
      size += type_size(p.type);
    }
    const std::uint64_t fit = remaining() / size;
    if (fit < e.count) {
      where_.index = fit;
      where_.eof();
    }
    p_ += e.count * size;
    return true;
  }

 private:
  bool swap_;
};

// How many records to reserve: never more than the remaining bytes could hold.
template <class Source>
std::size_t reserve_count(const Source& src, const Element& e) {
  std::size_t min_bytes = 0;
  for (const Property& p : e.properties)
    min_bytes += Source::kBinary ? type_size(p.is_list ? p.count_type : p.type) : 2;
  return static_cast<std::size_t>(
      std::min<std::uint64_t>(e.count, src.remaining() / std::max<std::size_t>(min_bytes, 1) + 1));
}

template <class Source>
std::uint64_t read_count(Source& src, const Property& p) {
  const double c = src.read(p.count_type);
  if (c < 0) src.fail("negative list count");
  if (c != std::floor(c)) src.fail("non-integer list count");
  // Clamped so the conversion is defined; so long a list runs out of items anyway.
  const std::uint64_t n = c < 1e18 ? static_cast<std::uint64_t>(c) : 1'000'000'000'000'000'000u;
  src.check_list(n, p.type);
  return n;
}

template <class Source>
void skip_property(Source& src, const Property& p) {
  const std::uint64_t n = p.is_list ? read_count(src, p) : 1;
  for (std::uint64_t i = 0; i < n; ++i) src.read(p.type);
}

class PlyParser {
 public:
  PlyParser(const std::string& file, LoadStats& stats, Diagnostics& diagnostics)
      : file_(file), stats_(stats), diagnostics_(diagnostics) {}

  MeshSource parse(std::string_view bytes) {
    const Header header = HeaderParser(bytes, file_).parse();
    const Layout lay = plan(header, file_);
    mesh_.loc = FileLoc{file_, 0};  // node, material and texture keep their defaults
    vertex_count_ = header.elements[lay.vertex].count;
    const std::string_view data = bytes.substr(header.data_offset);
    Where where{file_};
    if (header.format == Format::ascii) {
      AsciiSource src(data, header.end_line + 1, where);
      read_elements(src, header, lay, where);
    } else {
      BinarySource src(data, header.format == Format::binary_big_endian, where);
      read_elements(src, header, lay, where);
    }
    build_triangles(lay);
    return std::move(mesh_);
  }

 private:
  template <class Source>
  void read_elements(Source& src, const Header& header, const Layout& lay, Where& where) {
    for (std::size_t i = 0; i < header.elements.size(); ++i) {
      const Element& e = header.elements[i];
      where.element = &e;
      where.index = 0;
      if (e.properties.empty()) continue;  // such records hold no bytes, in any format
      if (i == lay.vertex) {
        read_vertices(src, e, lay, where);
      } else if (i == lay.face) {
        read_faces(src, e, lay.face_list, where);
      } else if (!src.skip_fixed(e)) {
        for (; where.index < e.count; ++where.index) {
          src.begin_record();
          for (const Property& p : e.properties) skip_property(src, p);
          src.end_record();
        }
      }
    }
  }

  template <class Source>
  void read_vertices(Source& src, const Element& e, const Layout& lay, Where& where) {
    const std::size_t reserve = reserve_count(src, e);
    mesh_.positions.reserve(reserve);
    if (lay.normals) mesh_.normals.reserve(reserve);
    if (lay.uvs) mesh_.uvs.reserve(reserve);
    std::array<double, 8> v{};
    for (; where.index < e.count; ++where.index) {
      src.begin_record();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const std::size_t slot = lay.vertex_slot[k];
        if (slot == kNone) {
          skip_property(src, e.properties[k]);
        } else {
          v[slot] = src.read(e.properties[k].type);
        }
      }
      src.end_record();
      // Binary floats may be NaN or infinite; ASCII tokens were checked when parsed.
      for (double x : v)
        if (!std::isfinite(x)) src.fail("non-finite value");
      mesh_.positions.push_back({v[0], v[1], v[2]});
      if (lay.normals) mesh_.normals.push_back(unit_normal({v[3], v[4], v[5]}, src.line()));
      if (lay.uvs) mesh_.uvs.push_back({v[6], v[7]});
    }
  }

  template <class Source>
  void read_faces(Source& src, const Element& e, std::size_t list, Where& where) {
    pending_.reserve(reserve_count(src, e));
    const Property& indices = e.properties[list];
    for (; where.index < e.count; ++where.index) {
      src.begin_record();
      const int line = src.line();
      polygon_.clear();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        if (k != list) {
          skip_property(src, e.properties[k]);
          continue;
        }
        const std::uint64_t n = read_count(src, indices);
        for (std::uint64_t j = 0; j < n; ++j)
          polygon_.push_back(to_index(src.read(indices.type), line, where.index));
      }
      src.end_record();
      if (polygon_.size() < 3)
        throw InputError(FileLoc{file_, line}, "face " + std::to_string(where.index) + " has " +
                                                   std::to_string(polygon_.size()) +
                                                   " vertices (need at least 3)");
      for (std::size_t j = 1; j + 1 < polygon_.size(); ++j)  // fan: (0, j, j+1)
        pending_.push_back({polygon_[0], polygon_[j], polygon_[j + 1]});
    }
  }

  std::uint32_t to_index(double d, int line, std::uint64_t face) const {
    const std::string where = "face " + std::to_string(face) + ": vertex index " + number_text(d);
    if (d != std::floor(d)) throw InputError(FileLoc{file_, line}, where + " is not an integer");
    if (d < 0 || d >= static_cast<double>(vertex_count_))
      throw InputError(FileLoc{file_, line}, where + " out of range (" +
                                                 std::to_string(vertex_count_) + " vertices)");
    return static_cast<std::uint32_t>(d);
  }

  Vec3d unit_normal(const Vec3d& n, int line) {
    // Scaled first so that tiny or huge components neither underflow nor overflow.
    const double m = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    if (m == 0) {
      diagnostics_.warn("zero-normal", FileLoc{file_, line},
                        "zero-length vertex normal: triangles using it get no normals");
      return {};
    }
    return normalize(n / m);
  }

  // After all elements, since faces may precede vertices and add_triangle needs positions.
  void build_triangles(const Layout& lay) {
    const auto has_normal = [&](std::uint32_t i) { return mesh_.normals[i] != Vec3d{}; };
    mesh_.triangles.reserve(pending_.size());
    for (const std::array<std::uint32_t, 3>& v : pending_) {
      MeshTriangle tri;
      tri.v = v;
      if (lay.normals && has_normal(v[0]) && has_normal(v[1]) && has_normal(v[2])) tri.n = v;
      if (lay.uvs) tri.t = v;
      add_triangle(mesh_, tri, stats_, diagnostics_);
    }
  }

  const std::string& file_;
  LoadStats& stats_;
  Diagnostics& diagnostics_;
  MeshSource mesh_;
  std::uint64_t vertex_count_ = 0;
  std::vector<std::array<std::uint32_t, 3>> pending_;
  std::vector<std::uint32_t> polygon_;
};

}  // namespace

MeshSource parse_ply(std::string_view bytes, const std::string& file_name, LoadStats& stats,
                     Diagnostics& diagnostics) {
  return PlyParser(file_name, stats, diagnostics).parse(bytes);
}

void read_ply(const std::filesystem::path& path, SceneDescription& scene,
              Diagnostics& diagnostics) {
  const std::string bytes = read_file_bytes(path);
  LoadStats stats;
  MeshSource mesh = parse_ply(bytes, path.string(), stats, diagnostics);
  if (scene.materials.empty()) scene.materials.push_back(Material{});
  scene.meshes.push_back(std::move(mesh));
  scene.stats.triangles_in_files += stats.triangles_in_files;
  scene.stats.zero_area_dropped += stats.zero_area_dropped;
  scene.stats.files_read += 1;
}

}  // namespace lvbrt
