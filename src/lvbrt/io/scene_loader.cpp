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

SceneDescription load_scene(const std::string& spec, const LoadOptions& options,
                            Diagnostics& diagnostics) {
  Stopwatch clock;
  if (spec.starts_with(kBuiltinPrefix)) {
    SceneDescription scene = make_builtin_scene(std::string_view(spec).substr(kBuiltinPrefix.size()));
    add_lights(scene, options.extra_lights);
    scene.stats.load_seconds = clock.seconds();
    return scene;
  }
  const std::filesystem::path path(spec);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".aff" || ext == ".nff") {
    SceneDescription scene = read_aff(path, options, diagnostics);
    add_lights(scene, options.extra_lights);
    return scene;
  }

  SceneDescription scene;
  scene.source = spec;
  if (ext == ".ply") {
    read_ply(path, scene, diagnostics);
  } else if (ext == ".obj") {
    read_obj(path, options, scene, diagnostics);
  } else {
    throw InputError(FileLoc{spec, 0}, "unknown scene format '" + ext + "' (supported: " +
                                           supported_scene_formats() + ")");
  }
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
