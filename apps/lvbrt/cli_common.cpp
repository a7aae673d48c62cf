#include "cli_common.h"

#include <unistd.h>

#include <charconv>
#include <iostream>

#include "lvbrt/base/error.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/io/scene_loader.h"

namespace lvbrt::cli {
namespace {

// "1,2,3" -> {1,2,3}; empty on any malformed field.
std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    double v = 0;
    const char* first = text.data() + start;
    const char* last = text.data() + end;
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || first == last || !std::isfinite(v)) return {};
    out.push_back(v);
    start = end + 1;
  }
  return out;
}

Vec3d parse_vec3(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(text);
  if (v.size() != 3) throw UsageError(option + ": expected x,y,z, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

PointLight parse_light(const std::string& text) {
  const std::vector<double> v = parse_numbers(text);
  if (v.size() != 3 && v.size() != 6)
    throw UsageError("--light: expected x,y,z or x,y,z,r,g,b, got '" + text + "'");
  PointLight light;
  light.position = {v[0], v[1], v[2]};
  if (v.size() == 6) light.color = Rgb{float(v[3]), float(v[4]), float(v[5])};
  return light;
}

}  // namespace

void add_scene_options(CLI::App& cmd, SceneArgs& args) {
  cmd.add_option("scene", args.scene, "Scene: " + supported_scene_formats())->required();
  cmd.add_option("--time,-t", args.time, "Animation time of the snapshot (seconds)")->capture_default_str();
  cmd.add_option("--detail", args.detail, "AFF detail level for 'i' includes")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd.add_option("--tessellation", args.tessellation, "Segments around spheres and cones (default " +
                                                          std::to_string(kDefaultTessellation) + ")")
      ->check(CLI::Range(3, 4096));
  cmd.add_option("--texture-path", args.texture_paths, "Extra folder searched for textures (repeatable)");
  cmd.add_option("--light", args.lights,
                 "Add a point light x,y,z[,r,g,b] (repeatable); replaces the default rig of mesh files");
  auto* camera = cmd.add_option_group("camera", "Override the scene's camera");
  camera->add_option("--from", args.from, "Eye position x,y,z");
  camera->add_option("--at", args.at, "Point at the image centre x,y,z");
  camera->add_option("--up", args.up, "Up direction x,y,z");
  camera->add_option("--fov", args.fov, "Vertical field of view in degrees")->check(CLI::Range(0.01, 179.99));
  camera->add_option("--width", args.width, "Image width in pixels")->check(CLI::Range(1, 65536));
  camera->add_option("--height", args.height, "Image height in pixels")->check(CLI::Range(1, 65536));
}

LoadedScene load(const SceneArgs& args) {
  LoadOptions options;
  options.detail_level = args.detail;
  if (args.tessellation > 0) options.tessellation = args.tessellation;
  for (const std::string& p : args.texture_paths) options.texture_paths.emplace_back(p);
  for (const std::string& l : args.lights) options.extra_lights.push_back(parse_light(l));
  // Validate the camera options before spending time on loading.
  std::optional<Vec3d> from, at, up;
  if (!args.from.empty()) from = parse_vec3("--from", args.from);
  if (!args.at.empty()) at = parse_vec3("--at", args.at);
  if (!args.up.empty()) up = parse_vec3("--up", args.up);

  LoadedScene out;
  out.description = load_scene(args.scene, options, out.diagnostics);
  out.diagnostics.print(std::cerr);
  Stopwatch clock;
  out.scene = snapshot(out.description, args.time);
  out.snapshot_seconds = clock.seconds();

  Camera& cam = out.scene.camera;
  if (from) cam.from = *from;
  if (at) cam.at = *at;
  if (up) cam.up = *up;
  if (args.fov) cam.fov_y_deg = *args.fov;
  if (args.width) cam.width = *args.width;
  if (args.height) cam.height = *args.height;
  if (length(cam.at - cam.from) == 0) throw UsageError("--from/--at: the eye and the target coincide");
  if (length(cross(cam.at - cam.from, cam.up)) == 0) throw UsageError("--up: parallel to the view direction");
  return out;
}

int run_main(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lvbrt: error: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "lvbrt: error: " << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    if (e.loc().file.empty())
      std::cerr << "lvbrt: error: " << e.message() << '\n';
    else
      std::cerr << e.loc().str() << ": error: " << e.message() << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "lvbrt: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lvbrt: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

std::uint64_t host_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

}  // namespace lvbrt::cli
