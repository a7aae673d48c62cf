#include "lvbrt/io/aff_reader.h"

#include <cmath>
#include <map>
#include <memory>
#include <unordered_map>

#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/io/aff_cursor.h"
#include "lvbrt/io/aff_keyframes.h"
#include "lvbrt/io/aff_lexer.h"
#include "lvbrt/io/image_reader.h"
#include "lvbrt/scene/tessellate.h"

namespace lvbrt {
namespace {

namespace fs = std::filesystem;

// Normals further than this from unit length are reported (then normalized).
constexpr double kUnitTolerance = 1e-2;

Rgb rgb_of(const Vec3d& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

class AffReader {
 public:
  AffReader(const LoadOptions& options, Diagnostics& diagnostics, fs::path top_dir)
      : options_(options), diag_(diagnostics), top_dir_(std::move(top_dir)),
        detail_(options.detail_level) {}

  SceneDescription read(std::unique_ptr<const AffTokens> top) {
    Stopwatch clock;
    scene_.source = top->path;
    top_path_ = top->path;
    const AffTokens& file = *cache_.emplace(canonical_key(top->path), std::move(top)).first->second;
    ++scene_.stats.files_read;
    parse_file(file);
    finish();
    scene_.stats.load_seconds = clock.seconds();
    return std::move(scene_);
  }

 private:
  struct Block {
    enum Kind { kNode, kKeys } kind;
    FileLoc loc;
  };

  static std::string canonical_key(const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    return ec ? p.lexically_normal().string() : c.string();
  }

  void parse_file(const AffTokens& file) {
    if (file.high_byte_line != 0)
      diag_.warn("high-byte-comment", FileLoc{file.path, static_cast<int>(file.high_byte_line)},
                 "non-ASCII bytes in comments");
    include_stack_.push_back(canonical_key(file.path));
    const std::size_t depth_at_entry = blocks_.size();
    AffCursor cur(file);
    while (!cur.done()) command(cur, depth_at_entry);
    if (blocks_.size() != depth_at_entry) {
      const std::size_t open = blocks_.size() - depth_at_entry;
      throw InputError(FileLoc{file.path, cur.line()},
                       "end of file with " + std::to_string(open) + " open block" +
                           (open > 1 ? "s" : "") + " (innermost opened at line " +
                           std::to_string(blocks_.back().loc.line) + ")");
    }
    include_stack_.pop_back();
  }

  void command(AffCursor& cur, std::size_t depth_at_entry) {
    const AffToken& t = cur.next("command");
    const std::string_view c = t.text;
    const FileLoc loc = cur.loc_of(t);
    if (c == "v") return view(cur, loc);
    if (c == "b") return void(scene_.background = rgb_of(cur.vec3("b", "background colour")));
    if (c == "am") return void(scene_.ambient = rgb_of(cur.vec3("am", "ambient colour")));
    if (c == "l") return light(cur, loc, "l", "");
    if (c == "la") return light(cur, loc, "la", std::string(cur.next("la").text));
    if (c == "f") return nff_material(cur, loc);
    if (c == "fm") return aff_material(cur, loc);
    if (c == "s") return sphere(cur, loc);
    if (c == "c") return cone(cur, loc);
    if (c == "p") return polygon(cur, loc, false);
    if (c == "pp") return polygon(cur, loc, true);
    if (c == "tt") return textured_triangle(cur, loc, false);
    if (c == "ttp") return textured_triangle(cur, loc, true);
    if (c == "tpa") return animated_triangle(cur, loc);
    if (c == "m") return mesh(cur, loc);
    if (c == "i") return include(cur, loc);
    if (c == "d") return void(detail_ = static_cast<int>(cur.integer("d", "detail level")));
    if (c == "xs") return static_transform(cur, loc);
    if (c == "x") return animated_transform(cur, loc);
    if (c == "k") return keys(cur, loc);
    if (c == "a") return frame_range(cur);
    if (c == "}") {
      if (blocks_.empty()) cur.fail_at(t, "unmatched '}'");
      if (blocks_.size() <= depth_at_entry)
        cur.fail_at(t, "'}' closes a block opened in another file (braces must balance per file)");
      if (blocks_.back().kind == Block::kNode) node_stack_.pop_back();
      blocks_.pop_back();
      return;
    }
    if (c == "{") cur.fail_at(t, "'{' must follow 'x', 'xs' or 'k'");
    if (looks_numeric(c))
      cur.fail_at(t, "expected a command, found number " + quote_text(c) +
                         " (too many values for the previous command?)");
    cur.fail_at(t, "unknown command " + quote_text(c));
  }

  void view(AffCursor& cur, const FileLoc& loc) {
    if (view_loc_.line != 0)
      throw InputError(loc, "second 'v' command (the first is at " + view_loc_.str() + ")");
    view_loc_ = loc;
    Camera& cam = scene_.camera;
    cur.keyword("v", "from");
    cam.from = cur.vec3("v", "from");
    cur.keyword("v", "at");
    cam.at = cur.vec3("v", "at");
    cur.keyword("v", "up");
    cam.up = cur.vec3("v", "up");
    cur.keyword("v", "angle");
    cam.fov_y_deg = cur.number("v", "angle");
    cur.keyword("v", "hither");
    cam.hither = cur.number("v", "hither");
    if (cam.hither < 1e-4) cam.hither = 1.0;  // the reference's rule (aff-format.md §3.1)
    cur.keyword("v", "resolution");
    const long w = cur.integer("v", "resolution width");
    const long h = cur.integer("v", "resolution height");
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
      throw InputError(loc, "'v': invalid resolution " + std::to_string(w) + "x" + std::to_string(h));
    cam.width = static_cast<int>(w);
    cam.height = static_cast<int>(h);
    if (!(cam.fov_y_deg > 0 && cam.fov_y_deg < 180))
      throw InputError(loc, "'v': angle must be in (0, 180) degrees");
    if (length(cam.at - cam.from) == 0) throw InputError(loc, "'v': 'at' equals 'from'");
    if (length(cross(cam.at - cam.from, cam.up)) == 0)
      throw InputError(loc, "'v': 'up' is parallel to the view direction");
    scene_.has_view = true;
  }

  void light(AffCursor& cur, const FileLoc& loc, std::string_view cmd, std::string name) {
    SceneDescription::LightSource src;
    src.loc = loc;
    src.light.name = std::move(name);
    src.light.position = cur.vec3(cmd, "light position");
    // An optional colour: either three numbers follow or none.
    int numbers = 0;
    Vec3d color{1, 1, 1};
    while (numbers < 3 && cur.next_is_number()) color[numbers++] = cur.number(cmd, "light colour");
    if (numbers != 0 && numbers != 3)
      cur.fail(quote_text(cmd) + ": a light colour needs 3 numbers, found " +
               std::to_string(numbers));
    src.light.color = rgb_of(color);
    if (!node_stack_.empty())
      diag_.warn("light-in-block", loc, "light inside a transform block: its position is in world coordinates");
    scene_.lights.push_back(std::move(src));
  }

  void set_material(Material m, const FileLoc& loc) {
    if (m.transmittance > 0 && m.ior <= 0) {
      diag_.warn("ior-not-positive", loc, "transmittance > 0 with ior <= 0: using ior 1");
      m.ior = 1;
    }
    if (m.ior <= 0) m.ior = 1;
    for (std::size_t i = 0; i < scene_.materials.size(); ++i)
      if (scene_.materials[i] == m) return void(material_ = static_cast<std::uint32_t>(i));
    scene_.materials.push_back(m);
    material_ = static_cast<std::uint32_t>(scene_.materials.size() - 1);
  }

  void nff_material(AffCursor& cur, const FileLoc& loc) {
    const Vec3d rgb = cur.vec3("f", "colour");
    const double kd = cur.number("f", "Kd");
    const double ks = cur.number("f", "Ks");
    const double shine = cur.number("f", "shine");
    const double t = cur.number("f", "transmittance");
    const double ior = cur.number("f", "index of refraction");
    set_material(Material::from_nff(rgb_of(rgb), float(kd), float(ks), float(shine), float(t), float(ior)), loc);
  }

  void aff_material(AffCursor& cur, const FileLoc& loc) {
    Material m;
    m.ambient = rgb_of(cur.vec3("fm", "ambient colour"));
    m.diffuse = rgb_of(cur.vec3("fm", "diffuse colour"));
    m.specular = rgb_of(cur.vec3("fm", "specular colour"));
    m.shininess = static_cast<float>(cur.number("fm", "shine"));
    m.transmittance = static_cast<float>(cur.number("fm", "transmittance"));
    m.ior = static_cast<float>(cur.number("fm", "index of refraction"));
    set_material(m, loc);
  }

  std::uint32_t current_material() {
    if (material_ == kNoIndex) {  // geometry before any `f`/`fm`
      scene_.materials.push_back(Material{});
      material_ = static_cast<std::uint32_t>(scene_.materials.size() - 1);
    }
    return material_;
  }

  std::uint32_t current_node() const { return node_stack_.empty() ? kNoIndex : node_stack_.back(); }

  MeshSource& new_mesh(const FileLoc& loc, std::uint32_t texture = kNoIndex) {
    MeshSource& m = scene_.meshes.emplace_back();
    m.node = current_node();
    m.material = current_material();
    m.texture = texture;
    m.loc = loc;
    mergeable_mesh_ = kNoIndex;
    return m;
  }

  // Consecutive polygons and single triangles with the same state share one mesh, so that a
  // file of 10,000 `p` commands does not make 10,000 meshes.
  MeshSource& polygon_mesh(const FileLoc& loc, std::uint32_t texture) {
    if (mergeable_mesh_ != kNoIndex) {
      MeshSource& m = scene_.meshes[mergeable_mesh_];
      if (m.node == current_node() && m.material == current_material() && m.texture == texture)
        return m;
    }
    new_mesh(loc, texture);
    mergeable_mesh_ = static_cast<std::uint32_t>(scene_.meshes.size() - 1);
    return scene_.meshes.back();
  }

  // Unit normal, or zero for a zero vector (triangles using it fall back to flat shading).
  Vec3d checked_normal(const Vec3d& n, const FileLoc& loc) {
    const double len = length(n);
    if (len == 0) {
      diag_.warn("zero-normal", loc, "zero normals: using the geometric normal");
      return {0, 0, 0};
    }
    if (std::abs(len - 1) > kUnitTolerance)
      diag_.warn("unnormalized-normal", loc, "normals not of unit length: normalized");
    return n / len;
  }

  // Drops normal indices of triangles that use a zero normal.
  static void drop_zero_normals(const MeshSource& mesh, MeshTriangle& tri) {
    if (tri.n[0] == kNoIndex) return;
    for (std::uint32_t k : tri.n)
      if (mesh.normals[k] == Vec3d{0, 0, 0}) return void(tri.n = {kNoIndex, kNoIndex, kNoIndex});
  }

  void sphere(AffCursor& cur, const FileLoc& loc) {
    const Vec3d c = cur.vec3("s", "centre");
    const double r = cur.number("s", "radius");
    if (r == 0) throw InputError(loc, "'s': radius is zero");
    MeshSource& m = new_mesh(loc);
    append_sphere(m, c, r, options_.tessellation);
    scene_.stats.triangles_in_files += m.triangles.size();
  }

  void cone(AffCursor& cur, const FileLoc& loc) {
    const Vec3d base = cur.vec3("c", "base centre");
    double br = cur.number("c", "base radius");
    const Vec3d apex = cur.vec3("c", "apex centre");
    double ar = cur.number("c", "apex radius");
    if (base == apex) throw InputError(loc, "'c': base and apex centres are equal");
    // A negative base radius means inside only; the reference then negates both radii.
    const bool inside = br < 0;
    if (inside) {
      br = -br;
      ar = -ar;
    }
    if (br == 0 && ar == 0) throw InputError(loc, "'c': both radii are zero");
    MeshSource& m = new_mesh(loc);
    append_cone(m, base, inside ? -br : br, apex, std::abs(ar), options_.tessellation);
    scene_.stats.triangles_in_files += m.triangles.size();
  }

  void polygon(AffCursor& cur, const FileLoc& loc, bool with_normals) {
    const std::string_view cmd = with_normals ? "pp" : "p";
    const std::size_t n = cur.count(cmd, "vertex count", with_normals ? 6 : 3);
    if (n < 3)
      throw InputError(loc, quote_text(cmd) + ": a polygon needs at least 3 vertices, got " +
                                std::to_string(n));
    std::vector<Vec3d> vertices(n), normals(with_normals ? n : 0);
    for (std::size_t k = 0; k < n; ++k) {
      vertices[k] = cur.vec3(cmd, "vertex");
      if (with_normals) normals[k] = checked_normal(cur.vec3(cmd, "normal"), loc);
    }
    if (length(cross(vertices[1] - vertices[0], vertices[2] - vertices[0])) == 0)
      throw InputError(loc, quote_text(cmd) + ": the first two edges are collinear");
    MeshSource& m = polygon_mesh(loc, kNoIndex);
    const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
    const std::uint32_t nbase = static_cast<std::uint32_t>(m.normals.size());
    m.positions.insert(m.positions.end(), vertices.begin(), vertices.end());
    m.normals.insert(m.normals.end(), normals.begin(), normals.end());
    for (std::uint32_t k = 1; k + 1 < n; ++k) {
      MeshTriangle tri;
      tri.v = {base, base + k, base + k + 1};
      if (with_normals) tri.n = {nbase, nbase + k, nbase + k + 1};
      drop_zero_normals(m, tri);
      add_triangle(m, tri, scene_.stats, diag_);
    }
  }

  void textured_triangle(AffCursor& cur, const FileLoc& loc, bool with_normals) {
    const std::string_view cmd = with_normals ? "ttp" : "tt";
    const std::string name(cur.next(cmd).text);
    const std::uint32_t texture = texture_index(name, loc);
    Vec3d p[3], n[3];
    Vec2d uv[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = cur.vec3(cmd, "vertex");
      if (with_normals) n[k] = checked_normal(cur.vec3(cmd, "normal"), loc);
      uv[k].x = cur.number(cmd, "texture coordinate");
      uv[k].y = cur.number(cmd, "texture coordinate");
    }
    MeshSource& m = polygon_mesh(loc, texture);
    const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
    const std::uint32_t nbase = static_cast<std::uint32_t>(m.normals.size());
    const std::uint32_t tbase = static_cast<std::uint32_t>(m.uvs.size());
    MeshTriangle tri;
    for (std::uint32_t k = 0; k < 3; ++k) {
      m.positions.push_back(p[k]);
      m.uvs.push_back(uv[k]);
      tri.v[k] = base + k;
      tri.t[k] = tbase + k;
      if (with_normals) {
        m.normals.push_back(n[k]);
        tri.n[k] = nbase + k;
      }
    }
    drop_zero_normals(m, tri);
    add_triangle(m, tri, scene_.stats, diag_);
  }

  void animated_triangle(AffCursor& cur, const FileLoc& loc) {
    const std::size_t n = cur.count("tpa", "key count", 19);
    if (n < 1) throw InputError(loc, "'tpa': needs at least 1 key, got 0");
    AnimatedTriangle tri;
    tri.node = current_node();
    tri.material = current_material();
    tri.loc = loc;
    tri.keys.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      AnimatedTriangle::Key& key = tri.keys[k];
      const FileLoc key_loc = cur.loc();
      key.time = cur.number("tpa", "key time");
      if (k > 0 && !(key.time > tri.keys[k - 1].time))
        throw InputError(key_loc, "'tpa': key times must increase");
      for (int c = 0; c < 3; ++c) {
        key.position[c] = cur.vec3("tpa", "vertex");
        // tpa normals are routinely short (1e-5); they are normalized when evaluated.
        key.normal[c] = cur.vec3("tpa", "normal");
      }
    }
    ++scene_.stats.triangles_in_files;
    scene_.animated_triangles.push_back(std::move(tri));
  }

  void mesh(AffCursor& cur, const FileLoc& loc) {
    MeshSource& m = new_mesh(loc);
    cur.keyword("m", "vertices");
    const std::size_t nv = cur.count("m", "vertex count", 3);
    m.positions.resize(nv);
    for (Vec3d& p : m.positions) p = cur.vec3("m", "vertex coordinate");
    bool has_normals = false, has_uvs = false;
    if (!cur.done() && cur.peek().text == "normals") {
      cur.next("m");
      has_normals = true;
      const std::size_t nn = cur.count("m", "normal count", 3);
      m.normals.resize(nn);
      for (Vec3d& n : m.normals) n = checked_normal(cur.vec3("m", "normal"), loc);
    }
    if (!cur.done() && cur.peek().text == "texturecoords") {
      cur.next("m");
      has_uvs = true;
      const std::size_t nt = cur.count("m", "texture coordinate count", 2);
      const std::string name(cur.next("m").text);
      m.texture = texture_index(name, loc);
      m.uvs.resize(nt);
      for (Vec2d& uv : m.uvs) {
        uv.x = cur.number("m", "texture coordinate");
        uv.y = cur.number("m", "texture coordinate");
      }
    }
    cur.keyword("m", "triangles");
    const std::size_t per = 3 * (1 + has_normals + has_uvs);
    const std::size_t nf = cur.count("m", "triangle count", per);
    m.triangles.reserve(nf);
    const auto index = [&](std::size_t size, const char* what, std::size_t tri) {
      const AffToken& t = cur.peek();
      const long i = cur.integer("m", what);
      if (i < 0 || static_cast<std::size_t>(i) >= size)
        cur.fail_at(t, "'m': " + std::string(what) + " " + std::to_string(i) + " out of range (" +
                           (size == 0 ? std::string("the list is empty")
                                      : "0.." + std::to_string(size - 1)) +
                           ") in triangle " + std::to_string(tri));
      return static_cast<std::uint32_t>(i);
    };
    for (std::size_t f = 0; f < nf; ++f) {
      MeshTriangle tri;
      for (auto& v : tri.v) v = index(m.positions.size(), "vertex index", f);
      if (has_normals)
        for (auto& n : tri.n) n = index(m.normals.size(), "normal index", f);
      if (has_uvs)
        for (auto& t : tri.t) t = index(m.uvs.size(), "texture coordinate index", f);
      drop_zero_normals(m, tri);
      add_triangle(m, tri, scene_.stats, diag_);
    }
  }

  std::uint32_t texture_index(const std::string& name, const FileLoc& loc) {
    if (auto it = textures_by_name_.find(name); it != textures_by_name_.end()) {
      if (it->second == kNoIndex) diag_.warn("missing-texture:" + name, loc, "");
      return it->second;
    }
    std::vector<fs::path> candidates{top_dir_ / name, fs::path(loc.file).parent_path() / name};
    for (const fs::path& dir : options_.texture_paths) candidates.push_back(dir / name);
    std::uint32_t index = kNoIndex;
    for (const fs::path& p : candidates) {
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) continue;
      try {
        scene_.textures.push_back(std::make_shared<const Texture>(read_texture(p, name)));
      } catch (const InputError& e) {
        throw InputError(loc, "texture " + quote_text(name, 1024) + ": " + e.what());
      }
      index = static_cast<std::uint32_t>(scene_.textures.size() - 1);
      break;
    }
    if (index == kNoIndex)
      diag_.warn("missing-texture:" + name, loc,
                 "texture " + quote_text(name, 1024) + " not found: surfaces using it are untextured");
    textures_by_name_.emplace(name, index);
    return index;
  }

  void include(AffCursor& cur, const FileLoc& loc) {
    const long level = cur.integer("i", "detail level");
    const std::string name(cur.next("i").text);
    if (level > detail_) return;
    if (!options_.allow_includes) throw InputError(loc, "includes are disabled (" + quote_text(name, 1024) + ")");
    // Names resolve against the top-level file's folder (the reference's rule); the including
    // file's folder is the fallback for trees that are not flat.
    fs::path path = top_dir_ / name;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      const fs::path local = fs::path(loc.file).parent_path() / name;
      if (fs::exists(local, ec)) path = local;
    }
    const std::string key = canonical_key(path);
    for (std::size_t k = 0; k < include_stack_.size(); ++k) {
      if (include_stack_[k] != key) continue;
      std::string chain;
      for (std::size_t j = k; j < include_stack_.size(); ++j)
        chain += fs::path(include_stack_[j]).filename().string() + " -> ";
      throw InputError(loc, "include cycle: " + chain + fs::path(key).filename().string());
    }
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      std::string bytes;
      try {
        bytes = read_file_bytes(path);
      } catch (const InputError& e) {
        throw InputError(loc, "cannot read include " + quote_text(name, 1024) + ": " + e.message());
      }
      it = cache_.emplace(key, tokenize_aff(path.string(), std::move(bytes))).first;
      ++scene_.stats.files_read;
    }
    ++scene_.stats.includes_expanded;
    parse_file(*it->second);
  }

  void open_block(AffCursor& cur, std::string_view cmd, Block::Kind kind, const FileLoc& loc) {
    const AffToken& t = cur.next(cmd);
    if (t.text != "{")
      cur.fail_at(t, quote_text(cmd) + ": expected '{', found " + quote_text(t.text));
    blocks_.push_back(Block{kind, loc});
  }

  void push_node(TransformNode node) {
    node.parent = current_node();
    scene_.nodes.push_back(std::move(node));
    node_stack_.push_back(static_cast<std::uint32_t>(scene_.nodes.size() - 1));
    mergeable_mesh_ = kNoIndex;
  }

  void static_transform(AffCursor& cur, const FileLoc& loc) {
    const Vec3d s = cur.vec3("xs", "scale");
    const Vec3d axis = cur.vec3("xs", "rotation axis");
    const double deg = cur.number("xs", "rotation angle");
    const Vec3d tr = cur.vec3("xs", "translation");
    if (length(axis) == 0 && deg != 0) throw InputError(loc, "'xs': zero rotation axis with a non-zero angle");
    open_block(cur, "xs", Block::kNode, loc);
    TransformNode node;
    node.loc = loc;
    node.fixed = Transform::translate(tr) *
                 (length(axis) == 0 ? Transform() : Transform::rotate(axis, deg)) * Transform::scale(s);
    push_node(std::move(node));
  }

  void animated_transform(AffCursor& cur, const FileLoc& loc) {
    TransformNode node;
    node.loc = loc;
    node.animation_name = std::string(cur.next("x").text);
    if (node.animation_name == "{") throw InputError(loc, "'x': missing name before '{'");
    open_block(cur, "x", Block::kNode, loc);
    push_node(std::move(node));
  }

  void keys(AffCursor& cur, const FileLoc& loc) {
    const std::string name(cur.next("k").text);
    open_block(cur, "k", Block::kKeys, loc);
    Animation anim = read_keyframe_channels(cur, name, loc, diag_);
    blocks_.pop_back();
    if (auto it = animation_index_.find(anim.name); it != animation_index_.end()) {
      diag_.warn("k-redefined", loc, "keyframes for " + quote_text(anim.name, 1024) + " defined again: the last definition wins");
      scene_.animations[it->second] = std::move(anim);
    } else {
      animation_index_.emplace(anim.name, static_cast<std::uint32_t>(scene_.animations.size()));
      scene_.animations.push_back(std::move(anim));
    }
  }

  void frame_range(AffCursor& cur) {
    const FileLoc loc = cur.loc();
    FrameRange r;
    r.start = cur.number("a", "start time");
    r.end = cur.number("a", "end time");
    const long frames = cur.integer("a", "frame count");
    if (frames < 1) throw InputError(loc, "'a': frame count must be at least 1");
    r.frames = static_cast<int>(std::min<long>(frames, 1 << 30));
    scene_.frame_range = r;
  }

  // Resolves names once everything is read (a `k` may come before or after its `x`).
  void finish() {
    if (!scene_.has_view) throw InputError(FileLoc{top_path_, 0}, "no 'v' (view) command");
    std::vector<bool> used(scene_.animations.size(), false);
    for (TransformNode& node : scene_.nodes) {
      if (node.animation_name.empty()) continue;
      node.animation = scene_.find_animation(node.animation_name);
      if (node.animation == kNoIndex)
        diag_.warn("x-without-k", node.loc, "animated block " + quote_text(node.animation_name, 1024) + " has no keyframes: identity");
      else
        used[node.animation] = true;
    }
    scene_.camera_animation = scene_.find_animation("camera");
    if (scene_.camera_animation != kNoIndex) used[scene_.camera_animation] = true;
    for (auto& src : scene_.lights) {
      if (src.light.name.empty()) continue;
      src.animation = scene_.find_animation(src.light.name);
      if (src.animation != kNoIndex) used[src.animation] = true;
    }
    for (std::size_t i = 0; i < used.size(); ++i)
      if (!used[i])
        diag_.warn("k-without-x", scene_.animations[i].loc,
                   "keyframes for " + quote_text(scene_.animations[i].name, 1024) + " are not used by any block");
    if (scene_.materials.empty()) scene_.materials.push_back(Material{});
  }

  const LoadOptions& options_;
  Diagnostics& diag_;
  fs::path top_dir_;
  std::string top_path_;
  int detail_ = 0;
  SceneDescription scene_;
  std::unordered_map<std::string, std::unique_ptr<const AffTokens>> cache_;
  std::vector<std::string> include_stack_;
  std::vector<Block> blocks_;
  std::vector<std::uint32_t> node_stack_;
  std::uint32_t material_ = kNoIndex;
  std::uint32_t mergeable_mesh_ = kNoIndex;
  std::map<std::string, std::uint32_t> animation_index_;
  std::map<std::string, std::uint32_t> textures_by_name_;
  FileLoc view_loc_;
};

}  // namespace

SceneDescription read_aff(const fs::path& path, const LoadOptions& options, Diagnostics& diagnostics) {
  return AffReader(options, diagnostics, path.parent_path()).read(tokenize_aff(path.string(), read_file_bytes(path)));
}

SceneDescription read_aff_text(std::string_view text, const std::string& name,
                               const LoadOptions& options, Diagnostics& diagnostics) {
  return AffReader(options, diagnostics, fs::path(".")).read(tokenize_aff(name, std::string(text)));
}

}  // namespace lvbrt
