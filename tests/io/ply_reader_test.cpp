#include "lvbrt/io/ply_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/test_scenes.h"

namespace lvbrt {
namespace {

// --- A small PLY writer, so that every format is generated from one description. ---

struct PlyProp {
  std::string type;        // item type for lists
  std::string name;
  std::string count_type;  // empty: a scalar property
};

struct PlyElement {
  std::string name;
  std::vector<PlyProp> props;
  std::vector<std::vector<double>> records;  // flat values; a list is its count, then items
  long long declared_count = -1;             // -1: records.size()
};

template <class T>
void put(std::string& out, double value, bool big_endian) {
  std::array<unsigned char, sizeof(T)> bytes = std::bit_cast<std::array<unsigned char, sizeof(T)>>(
      static_cast<T>(value));
  if (big_endian != (std::endian::native == std::endian::big))
    std::reverse(bytes.begin(), bytes.end());
  out.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

void put_typed(std::string& out, const std::string& type, double v, bool big) {
  if (type == "char" || type == "int8") return put<std::int8_t>(out, v, big);
  if (type == "uchar" || type == "uint8") return put<std::uint8_t>(out, v, big);
  if (type == "short" || type == "int16") return put<std::int16_t>(out, v, big);
  if (type == "ushort" || type == "uint16") return put<std::uint16_t>(out, v, big);
  if (type == "int" || type == "int32") return put<std::int32_t>(out, v, big);
  if (type == "uint" || type == "uint32") return put<std::uint32_t>(out, v, big);
  if (type == "float" || type == "float32") return put<float>(out, v, big);
  if (type == "double" || type == "float64") return put<double>(out, v, big);
  ADD_FAILURE() << "bad type in test: " << type;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  std::array<char, 32> buf{};
  return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr);
}

std::string write_ply(const std::vector<PlyElement>& elements, const std::string& format,
                      const std::string& eol = "\n") {
  std::string out = "ply" + eol + "format " + format + " 1.0" + eol + "comment generated" + eol;
  for (const PlyElement& e : elements) {
    const long long count = e.declared_count >= 0 ? e.declared_count : (long long)e.records.size();
    out += "element " + e.name + " " + std::to_string(count) + eol;
    for (const PlyProp& p : e.props) {
      out += "property ";
      if (!p.count_type.empty()) out += "list " + p.count_type + " ";
      out += p.type + " " + p.name + eol;
    }
  }
  out += "end_header" + eol;
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  for (const PlyElement& e : elements) {
    for (const std::vector<double>& r : e.records) {
      if (ascii) {
        for (std::size_t i = 0; i < r.size(); ++i) out += (i ? " " : "") + number(r[i]);
        out += eol;
        continue;
      }
      std::size_t i = 0;
      for (const PlyProp& p : e.props) {
        if (p.count_type.empty()) {
          put_typed(out, p.type, r.at(i++), big);
          continue;
        }
        // A count may claim more items than the record has: that is how bad files are made.
        const double n = r.at(i);
        put_typed(out, p.count_type, r.at(i++), big);
        for (double j = 0; j < n && i < r.size(); ++j) put_typed(out, p.type, r[i++], big);
      }
    }
  }
  return out;
}

const char* const kFormats[] = {"ascii", "binary_little_endian", "binary_big_endian"};

// A cube (six quads) with normals, uvs and unknown properties of every scalar type, plus a
// pentagon, an unknown `edge` element between vertices and faces and a `material` after.
std::vector<PlyElement> cube_with_extras() {
  PlyElement vertex{"vertex",
                    {{"double", "x", ""},
                     {"float64", "y", ""},
                     {"float", "z", ""},
                     {"float32", "confidence", ""},
                     {"float", "nx", ""},
                     {"float", "ny", ""},
                     {"float", "nz", ""},
                     {"uchar", "intensity", ""},
                     {"int8", "flags", ""},
                     {"short", "s16", ""},
                     {"ushort", "u16", ""},
                     {"uint8", "red", ""},
                     {"int", "i32", ""},
                     {"uint", "u32", ""},
                     {"float", "u", ""},
                     {"float", "v", ""},
                     {"char", "tag", "uchar"}},
                    {}};
  for (int i = 0; i < 8; ++i) {
    const double x = i & 1, y = (i >> 1) & 1, z = (i >> 2) & 1;
    vertex.records.push_back({x, y, z, 0.75, 2 * x - 1, 2 * y - 1, 2 * z - 1, 200, -3, -300,
                              60000, 7, -70000, 4000000000.0, x * 0.5 + 0.25, y * 0.25, 2, -1, 5});
  }
  for (int i = 0; i < 5; ++i) {  // pentagon corners in the plane z = 3
    const double a = 2 * 3.141592653589793 * i / 5;
    const double x = std::round(std::cos(a) * 64) / 64, y = std::round(std::sin(a) * 64) / 64;
    vertex.records.push_back({x, y, 3, 0.5, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 0.5, 0.5, 0});
  }
  PlyElement edge{"edge", {{"int", "vertex1", ""}, {"int", "vertex2", ""}, {"uchar", "red", ""}},
                  {{0, 1, 255}, {1, 3, 0}}};
  PlyElement face{"face",
                  {{"uchar", "flags", ""},
                   {"int", "vertex_indices", "uchar"},
                   {"float", "texcoord", "ushort"},
                   {"double", "quality", ""}},
                  {}};
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    face.records.push_back({1, 4, double(q[0]), double(q[1]), double(q[2]), double(q[3]), 2,
                            0.5, 0.25, -1.5});
  face.records.push_back({0, 5, 8, 9, 10, 11, 12, 0, 2.5});
  PlyElement material{"material", {{"uchar", "name", "int"}, {"float", "shine", ""}},
                      {{3, 'a', 'b', 'c', 0.5}}};
  return {vertex, edge, face, material};
}

MeshSource parse(const std::string& bytes, LoadStats& stats, Diagnostics& diagnostics) {
  return parse_ply(bytes, "mem.ply", stats, diagnostics);
}

MeshSource parse(const std::string& bytes) {
  LoadStats stats;
  Diagnostics diagnostics;
  return parse(bytes, stats, diagnostics);
}

std::string error_of(const std::string& bytes) {
  try {
    parse(bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_same_mesh(const MeshSource& a, const MeshSource& b) {
  EXPECT_EQ(a.node, b.node);
  EXPECT_EQ(a.material, b.material);
  EXPECT_EQ(a.texture, b.texture);
  EXPECT_EQ(a.loc.str(), b.loc.str());
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.uvs, b.uvs);
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    EXPECT_EQ(a.triangles[i].v, b.triangles[i].v) << "triangle " << i;
    EXPECT_EQ(a.triangles[i].n, b.triangles[i].n) << "triangle " << i;
    EXPECT_EQ(a.triangles[i].t, b.triangles[i].t) << "triangle " << i;
  }
}

// --- Round trip -------------------------------------------------------------------------

TEST(PlyReader, CubeIsIdenticalInAllThreeFormats) {
  const std::vector<PlyElement> cube = cube_with_extras();
  LoadStats ascii_stats;
  Diagnostics diagnostics;
  const MeshSource ascii = parse(write_ply(cube, "ascii"), ascii_stats, diagnostics);
  EXPECT_TRUE(diagnostics.empty());
  EXPECT_EQ(ascii_stats.triangles_in_files, 15u);  // 6 quads -> 12, pentagon -> 3
  EXPECT_EQ(ascii_stats.zero_area_dropped, 0u);
  ASSERT_EQ(ascii.positions.size(), 13u);
  ASSERT_EQ(ascii.triangles.size(), 15u);
  EXPECT_EQ(ascii.node, kNoIndex);
  EXPECT_EQ(ascii.material, 0u);
  EXPECT_EQ(ascii.texture, kNoIndex);
  EXPECT_EQ(ascii.loc.str(), "mem.ply");
  EXPECT_EQ(ascii.positions[7], (Vec3d{1, 1, 1}));
  EXPECT_NEAR(ascii.normals[7].x, 1 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(length(ascii.normals[0]), 1, 1e-15);
  EXPECT_EQ(ascii.uvs[7], (Vec2d{0.75, 0.25}));
  // Fan triangulation (0,k,k+1) of the first quad and of the pentagon.
  EXPECT_EQ(ascii.triangles[0].v, (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(ascii.triangles[1].v, (std::array<std::uint32_t, 3>{0, 3, 1}));
  EXPECT_EQ(ascii.triangles[14].v, (std::array<std::uint32_t, 3>{8, 11, 12}));
  for (const MeshTriangle& t : ascii.triangles) {
    EXPECT_EQ(t.n, t.v);
    EXPECT_EQ(t.t, t.v);
  }
  for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    LoadStats stats;
    expect_same_mesh(ascii, parse(write_ply(cube, format), stats, diagnostics));
    EXPECT_EQ(stats.triangles_in_files, 15u);
  }
  EXPECT_TRUE(diagnostics.empty());
}

TEST(PlyReader, CrlfLineEndsAreAccepted) {
  const std::vector<PlyElement> cube = cube_with_extras();
  expect_same_mesh(parse(write_ply(cube, "ascii")), parse(write_ply(cube, "ascii", "\r\n")));
  expect_same_mesh(parse(write_ply(cube, "binary_little_endian")),
                   parse(write_ply(cube, "binary_little_endian", "\r\n")));
}

TEST(PlyReader, AlternativePropertyNames) {
  using Names = std::array<const char*, 3>;  // u name, v name, face list name
  for (const Names& names : {Names{"s", "t", "vertex_index"},
                             Names{"texture_u", "texture_v", "vertex_indices"}}) {
    const std::vector<PlyElement> mesh{
        {"vertex",
         {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""},
          {"float", names[0], ""}, {"float", names[1], ""}},
         {{0, 0, 0, 0, 0}, {1, 0, 0, 1, 0}, {0, 1, 0, 0.5, 1}}},
        {"face", {{"uint", names[2], "uint8"}}, {{3, 0, 1, 2}}}};
    for (const char* format : kFormats) {
      const MeshSource m = parse(write_ply(mesh, format));
      ASSERT_EQ(m.triangles.size(), 1u) << names[2] << " " << format;
      EXPECT_EQ(m.uvs.at(2), (Vec2d{0.5, 1}));
      EXPECT_EQ(m.triangles[0].t, m.triangles[0].v);
      EXPECT_EQ(m.triangles[0].n[0], kNoIndex);  // no normals in the file
      EXPECT_TRUE(m.normals.empty());
    }
  }
}

TEST(PlyReader, FacesMayPrecedeVerticesAndTrailingBytesAreIgnored) {
  const std::vector<PlyElement> mesh{
      {"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}}},
      {"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}};
  for (const char* format : kFormats) {
    const MeshSource m = parse(write_ply(mesh, format) + "trailing garbage\n\x01\x02");
    EXPECT_EQ(m.triangles.size(), 1u) << format;
    EXPECT_EQ(m.positions.at(1), (Vec3d{1, 0, 0}));
  }
}

// --- Degenerate input -------------------------------------------------------------------

TEST(PlyReader, ZeroAreaTrianglesAreDroppedAndCounted) {
  const std::vector<PlyElement> mesh{
      {"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}},
      {"face", {{"int", "vertex_indices", "uchar"}},
       {{3, 0, 1, 2}, {3, 0, 0, 1}, {3, 0, 1, 3}, {4, 0, 1, 2, 2}}}};
  for (const char* format : kFormats) {
    LoadStats stats;
    Diagnostics diagnostics;
    const MeshSource m = parse(write_ply(mesh, format), stats, diagnostics);
    EXPECT_EQ(stats.triangles_in_files, 5u) << format;
    EXPECT_EQ(stats.zero_area_dropped, 3u);  // repeated corner, collinear, quad's 2nd fan
    EXPECT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(diagnostics.count("zero-area-triangle"), 3u);
  }
}

TEST(PlyReader, ZeroNormalsKeepTheTriangleWithoutNormals) {
  const std::vector<PlyElement> mesh{
      {"vertex",
       {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""},
        {"float", "nx", ""}, {"float", "ny", ""}, {"float", "nz", ""}},
       {{0, 0, 0, 0, 0, 3}, {1, 0, 0, 0, 0, 1}, {0, 1, 0, 0, 0, 0}, {1, 1, 0, 1e-300, 0, 1e-300}}},
      {"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}, {3, 1, 3, 0}}}};
  for (const char* format : {"ascii", "binary_big_endian"}) {
    LoadStats stats;
    Diagnostics diagnostics;
    const MeshSource m = parse(write_ply(mesh, format), stats, diagnostics);
    ASSERT_EQ(m.triangles.size(), 2u) << format;
    EXPECT_EQ(m.normals.at(0), (Vec3d{0, 0, 1}));
    EXPECT_EQ(m.normals.at(2), (Vec3d{0, 0, 0}));
    EXPECT_EQ(m.triangles[0].n, (std::array<std::uint32_t, 3>{kNoIndex, kNoIndex, kNoIndex}));
    EXPECT_EQ(m.triangles[0].v, (std::array<std::uint32_t, 3>{0, 1, 2}));
    // 1e-300 is a float zero in binary but a valid direction as an ASCII double.
    if (std::string(format) == "ascii") {
      EXPECT_EQ(diagnostics.count("zero-normal"), 1u);
      EXPECT_NEAR(m.normals.at(3).x, std::sqrt(0.5), 1e-15);
      EXPECT_EQ(m.triangles[1].n, m.triangles[1].v);
      ASSERT_EQ(diagnostics.warnings().size(), 1u);
      EXPECT_EQ(diagnostics.warnings()[0].first.str(), "mem.ply:16");  // vertex 2
    } else {
      EXPECT_EQ(diagnostics.count("zero-normal"), 2u);
    }
  }
}

// --- Malformed input --------------------------------------------------------------------

struct BadFile {
  const char* file;
  int line;  // 0: the message carries no line
  const char* message;
};

const BadFile kBadFiles[] = {
    {"ply_empty.ply", 1, "missing 'ply' magic"},
    {"ply_no_magic.ply", 1, "missing 'ply' magic"},
    {"ply_missing_format.ply", 2, "missing format line"},
    {"ply_bad_format.ply", 2, "unknown format 'asci'"},
    {"ply_bad_version.ply", 2, "unsupported ply version '2.0'"},
    {"ply_short_format.ply", 2, "bad format line: expected 'format TYPE 1.0'"},
    {"ply_unknown_keyword.ply", 4, "unknown header keyword 'elemnt'"},
    {"ply_bad_element.ply", 3, "bad element line: expected 'element NAME COUNT'"},
    {"ply_bad_count.ply", 3, "bad element count '-3'"},
    {"ply_duplicate_element.ply", 7, "duplicate element 'vertex'"},
    {"ply_property_before_element.ply", 3, "property before any element"},
    {"ply_bad_property_type.ply", 4, "unknown property type 'flaot'"},
    {"ply_bad_property.ply", 6, "bad property line: expected 'property TYPE NAME'"},
    {"ply_bad_list_property.ply", 8,
     "bad property line: expected 'property list COUNT_TYPE ITEM_TYPE NAME'"},
    {"ply_float_list_count.ply", 8, "list count type must be an integer type, got 'float'"},
    {"ply_duplicate_property.ply", 6, "duplicate property 'y' in element 'vertex'"},
    {"ply_missing_end_header.ply", 8, "missing end_header"},
    {"ply_list_x.ply", 3, "vertex property 'x' must not be a list"},
    {"ply_missing_z.ply", 3, "missing vertex property 'z'"},
    {"ply_partial_normals.ply", 3, "vertex normals need all of nx, ny, nz"},
    {"ply_partial_uv.ply", 3, "texture coordinates need both 's' and 't'"},
    {"ply_no_vertex.ply", 5, "missing element 'vertex'"},
    {"ply_missing_vertex_indices.ply", 7, "missing face list property 'vertex_indices'"},
    {"ply_scalar_vertex_indices.ply", 7, "face property 'vertex_indices' must be a list"},
    {"ply_float_vertex_indices.ply", 7, "face list 'vertex_indices' must have an integer item type"},
    {"ply_bad_number.ply", 11, "bad number '0.5x' in element 'vertex' 1"},
    {"ply_nan.ply", 12, "non-finite value 'nan' in element 'vertex' 2"},
    {"ply_inf.ply", 10, "non-finite value '-inf' in element 'vertex' 0"},
    {"ply_out_of_range_number.ply", 10, "number out of range '1e999' in element 'vertex' 0"},
    {"ply_too_few_values.ply", 11, "too few values in element 'vertex' 1"},
    {"ply_too_many_values.ply", 10, "too many values in element 'vertex' 0"},
    {"ply_truncated.ply", 0, "unexpected end of file in element 'vertex' (read 12 of 35947)"},
    {"ply_truncated_faces.ply", 0, "unexpected end of file in element 'face' (read 1 of 2)"},
    {"ply_huge_vertex_count.ply", 0,
     "unexpected end of file in element 'vertex' (read 3 of 4294967294)"},
    {"ply_huge_count.ply", 0,
     "unexpected end of file in element 'edge' (read 2 of 18446744073709551615)"},
    {"ply_too_many_vertices.ply", 3, "too many vertices (4294967295)"},
    {"ply_index_out_of_range.ply", 15, "face 1: vertex index 4 out of range (4 vertices)"},
    {"ply_negative_index.ply", 14, "face 0: vertex index -1 out of range (4 vertices)"},
    {"ply_fractional_index.ply", 14, "face 0: vertex index 1.5 is not an integer"},
    {"ply_two_vertex_face.ply", 14, "face 0 has 2 vertices (need at least 3)"},
    {"ply_negative_count.ply", 15, "negative list count in element 'face' 1"},
    {"ply_fractional_count.ply", 14, "non-integer list count in element 'face' 0"},
    {"ply_short_face.ply", 14, "too few values in element 'face' 0"},
    {"ply_crlf_bad_number.ply", 12, "bad number 'x' in element 'vertex' 2"},
    {"ply_binary_truncated.ply", 0, "unexpected end of file in element 'vertex' (read 2 of 4)"},
    {"ply_binary_index_out_of_range.ply", 0,
     "face 1: vertex index 70000 out of range (4 vertices)"},
};

TEST(PlyReader, EveryBadFileGivesItsMessage) {
  std::size_t on_disk = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::test_data("bad"))) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("ply_")) {
      ++on_disk;
      EXPECT_TRUE(std::any_of(std::begin(kBadFiles), std::end(kBadFiles),
                              [&](const BadFile& b) { return name == b.file; }))
          << name << " has no expected message";
    }
  }
  EXPECT_EQ(on_disk, std::size(kBadFiles));
  for (const BadFile& bad : kBadFiles) {
    const std::filesystem::path path = testing::test_data(std::string("bad/") + bad.file);
    const std::string expected =
        FileLoc{path.string(), bad.line}.str() + ": " + std::string(bad.message);
    SceneDescription scene;
    Diagnostics diagnostics;
    try {
      read_ply(path, scene, diagnostics);
      ADD_FAILURE() << bad.file << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), expected) << bad.file;
    }
    EXPECT_TRUE(scene.meshes.empty());
  }
}

std::vector<PlyElement> triangle_with(PlyElement face) {
  return {{"vertex",
           {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
           {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
          std::move(face)};
}

TEST(PlyReader, TruncatedBinaryNamesElementAndIndex) {
  const std::string full = write_ply(cube_with_extras(), "binary_little_endian");
  const std::size_t data = full.find("end_header\n") + 11;
  // A cube vertex is 62 bytes (its `tag` list has two items), a pentagon vertex 60.
  const std::size_t vertex_bytes = 8 + 8 + 4 * 5 + 1 + 1 + 2 + 2 + 1 + 4 + 4 + 4 + 4 + 1 + 2;
  EXPECT_EQ(error_of(full.substr(0, data + 5 * vertex_bytes + 7)),
            "mem.ply: unexpected end of file in element 'vertex' (read 5 of 13)");
  EXPECT_EQ(error_of(full.substr(0, data + 8 * vertex_bytes + 5 * 60 + 9 + 2)),
            "mem.ply: unexpected end of file in element 'edge' (read 1 of 2)");
  // Cut inside the last face's vertex_indices list.
  const std::size_t material = 4 + 3 + 4;
  EXPECT_EQ(error_of(full.substr(0, full.size() - material - 8 - 2 - 8)),
            "mem.ply: unexpected end of file in element 'face' (read 6 of 7)");
  EXPECT_EQ(error_of(full.substr(0, full.size() - 1)),
            "mem.ply: unexpected end of file in element 'material' (read 0 of 1)");
  EXPECT_NO_THROW(parse(full));
}

TEST(PlyReader, AbsurdBinaryCountsFailWithoutAllocating) {
  const auto start = std::chrono::steady_clock::now();
  // Huge element counts: the vertex storage must not be reserved from the header.
  PlyElement face{"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}}};
  std::vector<PlyElement> mesh = triangle_with(face);
  mesh.pop_back();
  mesh[0].declared_count = 4294967294;
  EXPECT_EQ(error_of(write_ply(mesh, "binary_little_endian")),
            "mem.ply: unexpected end of file in element 'vertex' (read 3 of 4294967294)");
  mesh = triangle_with(face);
  mesh[1].declared_count = std::numeric_limits<long long>::max();
  EXPECT_EQ(error_of(write_ply(mesh, "binary_big_endian")),
            "mem.ply: unexpected end of file in element 'face' (read 1 of 9223372036854775807)");
  // A skipped fixed-size element and a skipped element with a list, after the mesh.
  for (const std::string count_type : {"", "uint"}) {
    mesh = triangle_with(face);
    mesh.push_back(PlyElement{"edge", {{"int", "a", count_type}}, {}, 1LL << 62});
    EXPECT_EQ(error_of(write_ply(mesh, "binary_little_endian")),
              "mem.ply: unexpected end of file in element 'edge' (read 0 of 4611686018427387904)");
  }
  // A list count of 4e9 with a few bytes behind it.
  EXPECT_EQ(error_of(write_ply(triangle_with({"face", {{"int", "vertex_indices", "uint"}},
                                              {{4000000000.0, 0, 1, 2}}}),
                               "binary_little_endian")),
            "mem.ply: unexpected end of file in element 'face' (read 0 of 1)");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(PlyReader, BadBinaryValues) {
  PlyElement face{"face", {{"int", "vertex_indices", "char"}}, {{3, 0, 1, 2}, {-1}}};
  EXPECT_EQ(error_of(write_ply(triangle_with(face), "binary_little_endian")),
            "mem.ply: negative list count in element 'face' 1");
  face.records = {{3, 0, 1, 2}, {3, 0, 1, 100}};
  EXPECT_EQ(error_of(write_ply(triangle_with(face), "binary_big_endian")),
            "mem.ply: face 1: vertex index 100 out of range (3 vertices)");
  face.records = {{3, 0, 1, -2}};
  EXPECT_EQ(error_of(write_ply(triangle_with(face), "binary_big_endian")),
            "mem.ply: face 0: vertex index -2 out of range (3 vertices)");
  face.records = {{1, 0}};
  EXPECT_EQ(error_of(write_ply(triangle_with(face), "binary_little_endian")),
            "mem.ply: face 0 has 1 vertices (need at least 3)");
  face.records = {{3, 0, 1, 2}};
  std::vector<PlyElement> mesh = triangle_with(face);
  mesh[0].records[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of(write_ply(mesh, "binary_little_endian")),
            "mem.ply: non-finite value in element 'vertex' 2");
  mesh[0].records[2][1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(write_ply(mesh, "binary_big_endian")),
            "mem.ply: non-finite value in element 'vertex' 2");
}

TEST(PlyReader, ReadPlyAppendsMeshMaterialAndStats) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("lvbrt_ply_reader_test_" +
       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + ".ply");
  {
    std::ofstream out(path, std::ios::binary);
    out << write_ply(cube_with_extras(), "binary_big_endian");
  }
  SceneDescription scene;
  Diagnostics diagnostics;
  read_ply(path, scene, diagnostics);
  read_ply(path, scene, diagnostics);
  SceneDescription with_material;
  const Material red = Material::from_nff({1, 0, 0}, 1, 0, 0, 0, 1);
  with_material.materials.push_back(red);
  read_ply(path, with_material, diagnostics);
  std::filesystem::remove(path);
  EXPECT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0], Material{});
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[1].triangles.size(), 15u);
  EXPECT_EQ(scene.meshes[1].loc.str(), path.string());
  EXPECT_EQ(scene.stats.triangles_in_files, 30u);
  EXPECT_EQ(scene.stats.zero_area_dropped, 0u);
  EXPECT_EQ(scene.stats.files_read, 2u);
  EXPECT_EQ(scene.triangle_count(), 30u);
  ASSERT_EQ(with_material.materials.size(), 1u);  // material 0 existed: nothing added
  EXPECT_EQ(with_material.materials[0], red);
  EXPECT_EQ(with_material.meshes.at(0).material, 0u);
  EXPECT_EQ(with_material.stats.files_read, 1u);
  EXPECT_TRUE(diagnostics.empty());
  EXPECT_THROW(read_ply(path, with_material, diagnostics), InputError);  // removed above
}

// --- The shared Stanford bunny ----------------------------------------------------------

struct BunnyVariant {
  const char* file;
  std::size_t vertices, faces, dropped;
};

TEST(PlyReader, StanfordBunnyAllResolutions) {
  for (const BunnyVariant& b : {BunnyVariant{"bun_zipper.ply", 35947, 69451, 0},
                                BunnyVariant{"bun_zipper_res2.ply", 8171, 16301, 0},
                                BunnyVariant{"bun_zipper_res3.ply", 1889, 3851, 0},
                                BunnyVariant{"bun_zipper_res4.ply", 453, 948, 0}}) {
    LVBRT_REQUIRE_SCENE(path, std::string("stanford-bunny/") + b.file);
    SceneDescription scene;
    Diagnostics diagnostics;
    read_ply(path, scene, diagnostics);
    ASSERT_EQ(scene.meshes.size(), 1u) << b.file;
    const MeshSource& m = scene.meshes[0];
    EXPECT_EQ(m.positions.size(), b.vertices) << b.file;
    EXPECT_EQ(scene.stats.triangles_in_files, b.faces) << b.file;
    EXPECT_EQ(scene.stats.zero_area_dropped, b.dropped) << b.file;
    EXPECT_EQ(m.triangles.size(), b.faces - b.dropped) << b.file;
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(m.uvs.empty());
    EXPECT_EQ(diagnostics.count("zero-area-triangle"), b.dropped);
    EXPECT_EQ(scene.stats.files_read, 1u);
  }
}

TEST(PlyReader, StanfordBunnyFirstValues) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bun_zipper.ply");
  SceneDescription scene;
  Diagnostics diagnostics;
  read_ply(path, scene, diagnostics);
  const MeshSource& m = scene.meshes.at(0);
  EXPECT_EQ(m.positions.at(0), (Vec3d{-0.0378297, 0.12794, 0.00447467}));
  EXPECT_EQ(m.triangles.at(0).v, (std::array<std::uint32_t, 3>{21216, 21215, 20399}));
}

}  // namespace
}  // namespace lvbrt
