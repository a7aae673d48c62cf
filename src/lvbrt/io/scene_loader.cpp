#include "lvbrt/io/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "lvbrt/base/error.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/io/aff_reader.h"
#include "lvbrt/io/obj_reader.h"
#include "lvbrt/io/ply_reader.h"
#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/scene/framing.h"

namespace lvbrt {
namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";

void add_lights(SceneDescription& scene, const std::vector<PointLight>& lights) {
  for (const PointLight& l : lights)
    scene.lights.push_back({l, kNoIndex, FileLoc{"--light", 0}});
}

}  // namespace

std::string supported_scene_formats() {
  return "builtin:NAME (city, cornell), .aff/.nff (BART), .ply, .obj";
}

SceneFormat scene_format_of(const std::string& spec) {
  if (spec.starts_with(kBuiltinPrefix)) return SceneFormat::kBuiltin;
  std::string ext = std::filesystem::path(spec).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".aff" || ext == ".nff") return SceneFormat::kAff;
  if (ext == ".ply") return SceneFormat::kPly;
  if (ext == ".obj") return SceneFormat::kObj;
  throw InputError(FileLoc{spec, 0}, "unknown scene format " + quote_text(ext) + " (supported: " +
                                         supported_scene_formats() + ")");
}

const char* to_string(SceneFormat format) {
  switch (format) {
    case SceneFormat::kBuiltin: return "builtin";
    case SceneFormat::kAff: return "AFF";
    case SceneFormat::kPly: return "PLY";
    case SceneFormat::kObj: return "OBJ";
  }
  return "?";
}

SceneDescription load_scene(const std::string& spec, const LoadOptions& options,
                            Diagnostics& diagnostics) {
  Stopwatch clock;
  const SceneFormat format = scene_format_of(spec);
  if (format == SceneFormat::kBuiltin) {
    SceneDescription scene =
        make_builtin_scene(std::string_view(spec).substr(kBuiltinPrefix.size()), options.tessellation);
    add_lights(scene, options.extra_lights);
    scene.stats.load_seconds = clock.seconds();
    return scene;
  }
  const std::filesystem::path path(spec);
  if (format == SceneFormat::kAff) {
    SceneDescription scene = read_aff(path, options, diagnostics);
    add_lights(scene, options.extra_lights);
    return scene;
  }

  SceneDescription scene;
  scene.source = spec;
  if (format == SceneFormat::kPly)
    read_ply(path, scene, diagnostics);
  else
    read_obj(path, options, scene, diagnostics);
  if (scene.materials.empty()) scene.materials.push_back(Material{});
  const Aabbd bounds = static_bounds(scene);
  scene.camera = frame_bounds(bounds);
  scene.has_view = true;
  scene.ambient = Rgb{0.1f, 0.1f, 0.1f};
  scene.background = Rgb{0.1f, 0.1f, 0.15f};
  if (options.extra_lights.empty()) {
    for (const PointLight& l : default_light_rig(bounds, scene.camera))
      scene.lights.push_back({l, kNoIndex, FileLoc{"default light rig", 0}});
  } else {
    add_lights(scene, options.extra_lights);
  }
  scene.stats.load_seconds = clock.seconds();
  return scene;
}

}  // namespace lvbrt
