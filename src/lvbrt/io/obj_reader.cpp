#include "lvbrt/io/obj_reader.h"

#include <map>
#include <memory>
#include <sstream>

#include <tiny_obj_loader.h>

#include "lvbrt/base/error.h"
#include "lvbrt/io/image_reader.h"

namespace lvbrt {
namespace {

namespace fs = std::filesystem;

Rgb rgb_of(const tinyobj::real_t c[3]) { return {float(c[0]), float(c[1]), float(c[2])}; }

std::uint32_t load_texture(const std::string& name, const fs::path& obj_dir, const LoadOptions& options,
                           SceneDescription& scene, Diagnostics& diagnostics, const FileLoc& loc) {
  std::vector<fs::path> candidates{obj_dir / name};
  for (const fs::path& dir : options.texture_paths) candidates.push_back(dir / name);
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    scene.textures.push_back(std::make_shared<const Texture>(read_texture(p, name)));
    return static_cast<std::uint32_t>(scene.textures.size() - 1);
  }
  diagnostics.warn("missing-texture:" + name, loc,
                   "texture '" + name + "' not found: surfaces using it are untextured");
  return kNoIndex;
}

// tinyobjloader reports several problems in one string; the first line is the clearest.
std::string first_line(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line.empty() ? "malformed OBJ file" : line;
}

}  // namespace

void read_obj(const fs::path& path, const LoadOptions& options, SceneDescription& scene,
              Diagnostics& diagnostics) {
  const std::string file = path.string();
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // fan-triangulated below so zero-area faces are counted alike
  config.mtl_search_path = path.parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(file, config)) throw InputError(FileLoc{file, 0}, first_line(reader.Error()));
  if (!reader.Warning().empty())
    diagnostics.warn("obj-warning", FileLoc{file, 0}, first_line(reader.Warning()));

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::uint32_t material_base = static_cast<std::uint32_t>(scene.materials.size());
  std::vector<std::uint32_t> textures;
  for (const tinyobj::material_t& src : reader.GetMaterials()) {
    Material m;
    m.ambient = rgb_of(src.ambient);
    m.diffuse = rgb_of(src.diffuse);
    m.specular = rgb_of(src.specular);
    m.shininess = float(src.shininess);
    m.transmittance = float(1.0 - src.dissolve);
    m.ior = src.ior > 0 ? float(src.ior) : 1.0f;
    scene.materials.push_back(m);
    textures.push_back(src.diffuse_texname.empty()
                           ? kNoIndex
                           : load_texture(src.diffuse_texname, path.parent_path(), options, scene,
                                          diagnostics, FileLoc{file, 0}));
  }
  const std::uint32_t default_material = static_cast<std::uint32_t>(scene.materials.size());
  scene.materials.push_back(Material{});

  const std::size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3,
                    nt = attrib.texcoords.size() / 2;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    // One mesh per material used by the shape, each holding the attribute lists it indexes.
    std::map<int, MeshSource> by_material;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const std::size_t count = shape.mesh.num_face_vertices[f];
      const int mat_id = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      const bool known = mat_id >= 0 && static_cast<std::size_t>(mat_id) < textures.size();
      auto [it, fresh] = by_material.try_emplace(known ? mat_id : -1);
      MeshSource& mesh = it->second;
      if (fresh) {
        mesh.material = known ? material_base + mat_id : default_material;
        mesh.texture = known ? textures[mat_id] : kNoIndex;
        mesh.loc = FileLoc{file, 0};
        mesh.positions.reserve(nv);
        for (std::size_t i = 0; i < nv; ++i)
          mesh.positions.push_back({attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]});
        for (std::size_t i = 0; i < nn; ++i)
          mesh.normals.push_back(normalize(Vec3d{attrib.normals[3 * i], attrib.normals[3 * i + 1], attrib.normals[3 * i + 2]}));
        for (std::size_t i = 0; i < nt; ++i)
          mesh.uvs.push_back({attrib.texcoords[2 * i], attrib.texcoords[2 * i + 1]});
      }
      const auto corner = [&](std::size_t k, MeshTriangle& tri, int slot) {
        const tinyobj::index_t& idx = shape.mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= nv)
          throw InputError(FileLoc{file, 0}, "face " + std::to_string(f) + " of '" + shape.name +
                                                 "' uses a vertex index out of range");
        tri.v[slot] = static_cast<std::uint32_t>(idx.vertex_index);
        if (idx.normal_index >= 0 && static_cast<std::size_t>(idx.normal_index) < nn)
          tri.n[slot] = static_cast<std::uint32_t>(idx.normal_index);
        if (idx.texcoord_index >= 0 && static_cast<std::size_t>(idx.texcoord_index) < nt)
          tri.t[slot] = static_cast<std::uint32_t>(idx.texcoord_index);
      };
      for (std::size_t k = 1; k + 1 < count; ++k) {
        MeshTriangle tri;
        corner(0, tri, 0);
        corner(k, tri, 1);
        corner(k + 1, tri, 2);
        // Normals or uvs given for only some corners are dropped for the whole triangle.
        if (tri.n[0] == kNoIndex || tri.n[1] == kNoIndex || tri.n[2] == kNoIndex) tri.n = {kNoIndex, kNoIndex, kNoIndex};
        if (tri.t[0] == kNoIndex || tri.t[1] == kNoIndex || tri.t[2] == kNoIndex) tri.t = {kNoIndex, kNoIndex, kNoIndex};
        add_triangle(mesh, tri, scene.stats, diagnostics);
      }
      offset += count;
    }
    for (auto& [id, mesh] : by_material)
      if (!mesh.triangles.empty()) scene.meshes.push_back(std::move(mesh));
  }
  ++scene.stats.files_read;
}

}  // namespace lvbrt
