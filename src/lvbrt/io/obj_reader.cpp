// OBJ reader: one pass over the lines, with the statement's line in every error. Vertices,
// normals and texture coordinates are kept per file; each (group, material) mesh copies the
// ones its faces use, so many groups over one big vertex list do not multiply it.

#include "lvbrt/io/obj_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <tiny_obj_loader.h>

#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"
#include "lvbrt/base/parse_number.h"
#include "lvbrt/io/image_reader.h"
#include "lvbrt/io/text_lines.h"

namespace lvbrt {
namespace {

namespace fs = std::filesystem;

// Statements of the OBJ specification that we accept and ignore (free-form geometry, display
// and rendering attributes); anything not known is an error, so junk is not read as empty.
constexpr std::array<std::string_view, 26> kIgnoredStatements{
    "vp",  "cstype", "deg",    "bmat",   "step",     "curv",     "curv2", "surf",  "parm",
    "trim", "hole",  "scrv",   "sp",     "end",      "con",      "mg",    "lod",   "usemap",
    "maplib", "bevel", "c_interp", "d_interp", "ctech", "stech", "shadow_obj", "trace_obj"};

Rgb rgb_of(const tinyobj::real_t c[3]) { return {float(c[0]), float(c[1]), float(c[2])}; }

bool finite_material(const tinyobj::material_t& m) {
  for (const tinyobj::real_t* c : {m.ambient, m.diffuse, m.specular})
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(c[i])) return false;
  return std::isfinite(m.shininess) && std::isfinite(m.dissolve) && std::isfinite(m.ior);
}

std::uint32_t load_texture(const std::string& name, const std::vector<fs::path>& folders, const LoadOptions& options,
                           SceneDescription& scene, Diagnostics& diagnostics, const FileLoc& loc) {
  std::vector<fs::path> candidates;
  for (const fs::path& dir : folders) candidates.push_back(dir / name);
  for (const fs::path& dir : options.texture_paths) candidates.push_back(dir / name);
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    scene.textures.push_back(std::make_shared<const Texture>(read_texture(p, name)));
    return static_cast<std::uint32_t>(scene.textures.size() - 1);
  }
  diagnostics.warn("missing-texture:" + name, loc,
                   "texture " + quote_text(name, 1024) + " not found: surfaces using it are untextured");
  return kNoIndex;
}

/// One mesh being filled: the file's indices it uses, mapped to its own.
struct MeshBuild {
  MeshSource mesh;
  int material = -1;  // index into the OBJ's materials; -1: the default material
  std::unordered_map<std::uint32_t, std::uint32_t> v, n, t;
};

class ObjParser {
 public:
  ObjParser(const std::string& file, const fs::path& folder, const LoadOptions& options, SceneDescription& scene,
            Diagnostics& diagnostics)
      : file_(file), folder_(folder), options_(options), scene_(scene), diag_(diagnostics) {}

  void parse(std::string_view bytes) {
    std::vector<std::string_view> tokens;
    std::string joined;  // a statement continued with '\' over several lines
    std::size_t pos = 0;
    int next_number = 1;  // of the next physical line
    while (pos < bytes.size()) {
      line_ = next_number;
      std::string_view text = next_physical_line(bytes, pos, next_number);
      if (!text.empty() && text.back() == '\\') {
        joined.assign(text.substr(0, text.size() - 1));
        while (pos < bytes.size()) {
          const std::string_view more = next_physical_line(bytes, pos, next_number);
          const bool continues = !more.empty() && more.back() == '\\';
          joined += ' ';
          joined += continues ? more.substr(0, more.size() - 1) : more;
          if (!continues) break;
        }
        text = joined;
      }
      text = text.substr(0, text.find('#'));
      split_blanks(text, tokens);
      if (!tokens.empty()) statement(tokens);
    }
    finish();
  }

 private:
  // The line at `pos` without its end of line ('\n', and a '\r' before it); advances pos.
  static std::string_view next_physical_line(std::string_view bytes, std::size_t& pos, int& line_count) {
    std::string_view text = next_line(bytes, pos);
    ++line_count;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    return text;
  }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(loc(), message); }
  FileLoc loc() const { return FileLoc{file_, line_}; }

  void statement(const std::vector<std::string_view>& tok) {
    const std::string_view key = tok[0];
    const std::size_t values = tok.size() - 1;
    if (key == "v") {
      if (values != 3 && values != 4 && values != 6 && values != 7)
        fail("'v': expected x y z [w] [r g b], found " + std::to_string(values) + " values");
      check_room(positions_.size(), "vertices");
      positions_.push_back({number(tok[1]), number(tok[2]), number(tok[3])});
      for (std::size_t i = 4; i < tok.size(); ++i) number(tok[i]);  // w and colour: checked, unused
    } else if (key == "vn") {
      if (values != 3) fail("'vn': expected x y z, found " + std::to_string(values) + " values");
      check_room(normals_.size(), "normals");
      normals_.push_back(unit_normal({number(tok[1]), number(tok[2]), number(tok[3])}));
    } else if (key == "vt") {
      if (values < 1 || values > 3) fail("'vt': expected u [v [w]], found " + std::to_string(values) + " values");
      check_room(uvs_.size(), "texture coordinates");
      const double u = number(tok[1]);
      const double v = values >= 2 ? number(tok[2]) : 0.0;
      if (values == 3) number(tok[3]);
      uvs_.push_back({u, v});
    } else if (key == "f") {
      face(tok);
    } else if (key == "o" || key == "g") {
      end_group();
    } else if (key == "usemtl") {
      if (values < 1) fail("'usemtl': expected a material name");
      use_material(std::string(tok[1]));
    } else if (key == "mtllib") {
      if (values < 1) fail("'mtllib': expected a file name");
      for (std::size_t i = 1; i < tok.size(); ++i) load_library(std::string(tok[i]));
    } else if (key == "s") {
      // Smoothing groups: the file's normals are used as given.
    } else if (key == "l" || key == "p") {
      diag_.warn("obj-lines-points", loc(), "lines and points ('l', 'p') are not rendered");
    } else if (std::find(kIgnoredStatements.begin(), kIgnoredStatements.end(), key) != kIgnoredStatements.end()) {
      diag_.warn("obj-ignored-statement", loc(),
                 "free-form geometry and display statements are ignored (" + quote_text(key) + ")");
    } else {
      fail("unknown statement " + quote_text(key));
    }
  }

  double number(std::string_view token) const {
    double value = 0;
    const NumberStatus status = parse_double(token, value);
    if (status != NumberStatus::kOk) fail(number_problem(status, token));
    return value;
  }

  // Indices are 32-bit in meshes; kNoIndex is reserved.
  void check_room(std::size_t count, const char* what) const {
    if (count >= kNoIndex - 1) fail(std::string("more ") + what + " than lvbrt's 32-bit indices can address");
  }

  Vec3d unit_normal(const Vec3d& n) {
    // Scaled first so that tiny or huge components neither underflow nor overflow.
    const double m = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    if (m == 0) {
      diag_.warn("zero-normal", loc(), "zero-length vertex normal: triangles using it get no normals");
      return {};
    }
    return normalize(n / m);
  }

  // A 1-based or negative (relative) OBJ index into a list of `count` items defined so far.
  std::uint32_t resolve(std::string_view token, std::size_t count, const char* what) const {
    long long i = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
    if (token.empty() || ec != std::errc() || ptr != token.data() + token.size())
      fail(std::string("'f': bad ") + what + " index " + quote_text(token));
    if (i == 0) fail(std::string("'f': ") + what + " index 0 (OBJ indices start at 1)");
    const long long n = static_cast<long long>(count);
    const long long k = i > 0 ? i - 1 : n + i;
    if (k < 0 || k >= n)
      fail(std::string("'f': ") + what + " index " + std::to_string(i) + " out of range (" + std::to_string(count) +
           " defined so far)");
    return static_cast<std::uint32_t>(k);
  }

  static std::uint32_t local(std::unordered_map<std::uint32_t, std::uint32_t>& map, std::uint32_t file_index,
                             auto& list, const auto& value) {
    const auto [it, fresh] = map.try_emplace(file_index, static_cast<std::uint32_t>(list.size()));
    if (fresh) list.push_back(value);
    return it->second;
  }

  void face(const std::vector<std::string_view>& tok) {
    const std::size_t corners = tok.size() - 1;
    if (corners < 3) fail("'f': a face needs at least 3 vertices, found " + std::to_string(corners));
    ++faces_;
    MeshBuild& b = current_mesh();
    corners_.clear();
    for (std::size_t c = 1; c < tok.size(); ++c) {
      // v, v/t, v//n or v/t/n
      const std::string_view corner = tok[c];
      const std::size_t s1 = corner.find('/');
      const std::size_t s2 = s1 == std::string_view::npos ? s1 : corner.find('/', s1 + 1);
      if (s2 != std::string_view::npos && corner.find('/', s2 + 1) != std::string_view::npos)
        fail("'f': bad vertex " + quote_text(corner) + " (expected v, v/vt, v//vn or v/vt/vn)");
      const std::string_view vs = corner.substr(0, s1);
      const std::string_view ts = s1 == std::string_view::npos ? std::string_view{} : corner.substr(s1 + 1, s2 - s1 - 1);
      const std::string_view ns = s2 == std::string_view::npos ? std::string_view{} : corner.substr(s2 + 1);
      Corner k;
      const std::uint32_t v = resolve(vs, positions_.size(), "vertex");
      k.v = local(b.v, v, b.mesh.positions, positions_[v]);
      if (!ts.empty()) {
        const std::uint32_t t = resolve(ts, uvs_.size(), "texture coordinate");
        k.t = local(b.t, t, b.mesh.uvs, uvs_[t]);
      }
      if (!ns.empty()) {
        const std::uint32_t n = resolve(ns, normals_.size(), "normal");
        k.n = normals_[n] == Vec3d{} ? kNoIndex : local(b.n, n, b.mesh.normals, normals_[n]);
      }
      corners_.push_back(k);
    }
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k) {
      const std::array<const Corner*, 3> c{&corners_[0], &corners_[k], &corners_[k + 1]};
      MeshTriangle tri;
      for (int i = 0; i < 3; ++i) {
        tri.v[i] = c[i]->v;
        tri.n[i] = c[i]->n;
        tri.t[i] = c[i]->t;
      }
      // Normals or uvs given for only some corners (or a zero normal) are dropped for the triangle.
      if (std::count(tri.n.begin(), tri.n.end(), kNoIndex) > 0) tri.n = {kNoIndex, kNoIndex, kNoIndex};
      if (std::count(tri.t.begin(), tri.t.end(), kNoIndex) > 0) tri.t = {kNoIndex, kNoIndex, kNoIndex};
      add_triangle(b.mesh, tri, scene_.stats, diag_);
    }
  }

  MeshBuild& current_mesh() {
    const auto [it, fresh] = group_.try_emplace(material_);
    if (fresh) {
      it->second.material = material_;
      it->second.mesh.loc = loc();
    }
    return it->second;
  }

  // `o` or `g`: the meshes so far belong to the previous group.
  void end_group() {
    for (auto& [material, b] : group_)
      if (!b.mesh.triangles.empty()) built_.push_back(std::move(b));
    group_.clear();
  }

  void use_material(const std::string& name) {
    const auto it = material_ids_.find(name);
    if (it != material_ids_.end()) {
      material_ = it->second;
      return;
    }
    material_ = -1;
    diag_.warn("obj-unknown-material", loc(),
               "material " + quote_text(name, 1024) + " is not defined by a material library: default material");
  }

  void load_library(const std::string& name) {
    if (!options_.allow_includes) {
      diag_.warn("obj-mtllib-disabled", loc(), "material libraries are disabled: " + quote_text(name, 1024) + " not read");
      return;
    }
    const fs::path path = folder_ / name;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      diag_.warn("missing-mtl:" + name, loc(),
                 "material library " + quote_text(name, 1024) + " not found: its materials are the default");
      return;
    }
    std::istringstream text(read_file_bytes(path, loc()));
    std::string warning, error;
    const std::size_t first = materials_.size();
    tinyobj::LoadMtl(&material_ids_, &materials_, &text, &warning, &error);
    ++scene_.stats.files_read;
    if (!warning.empty())
      diag_.warn("mtl-warning", FileLoc{path.string(), 0}, warning.substr(0, warning.find('\n')));
    for (std::size_t i = first; i < materials_.size(); ++i) {
      if (!finite_material(materials_[i]))
        throw InputError(FileLoc{path.string(), 0}, "material " + quote_text(materials_[i].name, 1024) + ": non-finite value");
      material_folders_.push_back(path.parent_path());
    }
  }

  void finish() {
    end_group();
    if (faces_ == 0) diag_.warn("obj-no-faces", FileLoc{file_, 0}, "no faces: the file holds nothing to render");
    const auto base = static_cast<std::uint32_t>(scene_.materials.size());
    for (const tinyobj::material_t& src : materials_) {
      Material m;
      m.ambient = rgb_of(src.ambient);
      m.diffuse = rgb_of(src.diffuse);
      m.specular = rgb_of(src.specular);
      m.shininess = float(src.shininess);
      m.transmittance = float(1.0 - src.dissolve);
      m.ior = src.ior > 0 ? float(src.ior) : 1.0f;
      scene_.materials.push_back(m);
    }
    const auto fallback = static_cast<std::uint32_t>(scene_.materials.size());
    scene_.materials.push_back(Material{});
    std::vector<std::optional<std::uint32_t>> textures(materials_.size());  // loaded when first used
    for (MeshBuild& b : built_) {
      MeshSource& mesh = b.mesh;
      if (b.material < 0) {
        mesh.material = fallback;
      } else {
        const auto m = static_cast<std::size_t>(b.material);
        mesh.material = base + static_cast<std::uint32_t>(m);
        if (!textures[m]) {
          const std::string& name = materials_[m].diffuse_texname;
          textures[m] = name.empty() ? kNoIndex
                                     : load_texture(name, {material_folders_[m], folder_}, options_, scene_, diag_, mesh.loc);
        }
        mesh.texture = *textures[m];
      }
      scene_.meshes.push_back(std::move(mesh));
    }
    ++scene_.stats.files_read;
  }

  struct Corner {
    std::uint32_t v = kNoIndex, n = kNoIndex, t = kNoIndex;
  };

  const std::string& file_;
  fs::path folder_;
  const LoadOptions& options_;
  SceneDescription& scene_;
  Diagnostics& diag_;
  int line_ = 0;
  std::vector<Vec3d> positions_, normals_;  // normals: unit, or zero for a zero-length one
  std::vector<Vec2d> uvs_;
  std::vector<tinyobj::material_t> materials_;
  std::vector<fs::path> material_folders_;  // where each material's library lies (its textures)
  std::map<std::string, int> material_ids_;
  int material_ = -1;
  std::map<int, MeshBuild> group_;  // the current group's meshes by material
  std::vector<MeshBuild> built_;
  std::vector<Corner> corners_;
  std::uint64_t faces_ = 0;
};

}  // namespace

void parse_obj(std::string_view bytes, const std::string& file_name, const fs::path& folder, const LoadOptions& options,
               SceneDescription& scene, Diagnostics& diagnostics) {
  ObjParser(file_name, folder, options, scene, diagnostics).parse(bytes);
}

void read_obj(const fs::path& path, const LoadOptions& options, SceneDescription& scene, Diagnostics& diagnostics) {
  parse_obj(read_file_bytes(path), path.string(), path.parent_path(), options, scene, diagnostics);
}

}  // namespace lvbrt
