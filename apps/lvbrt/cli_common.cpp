#include "cli_common.h"

#include <pthread.h>
#include <tbb/info.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <thread>

#include "build_info.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/output_file.h"
#include "lvbrt/base/parse_number.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/io/scene_loader.h"

namespace lvbrt::cli {
namespace {

const CLI::App* g_app = nullptr;  // for quiet(): the parsed command line

// The largest image edge the options accept.
constexpr int kMaxImageEdge = 65536;

// "1,2,3" -> {1,2,3}; empty on any malformed or non-finite field.
std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    double v = 0;
    if (parse_double(std::string_view(text).substr(start, end - start), v) != NumberStatus::kOk) return {};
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

// Scene options the scene's format has no use for are errors, not silently ignored.
void check_scene_options(const SceneArgs& args, SceneFormat format) {
  const std::string what = format == SceneFormat::kBuiltin ? "built-in scenes" : std::string(to_string(format)) + " files";
  if (args.detail && format != SceneFormat::kAff)
    throw UsageError("--detail: only AFF scenes have detail levels ('i' includes), not " + what);
  if (args.tessellation && (format == SceneFormat::kPly || format == SceneFormat::kObj))
    throw UsageError("--tessellation: " + what + " have no spheres or cones to tessellate");
  if (!args.texture_paths.empty() && (format == SceneFormat::kBuiltin || format == SceneFormat::kPly))
    throw UsageError("--texture-path: " + what + " use no texture files");
}

void print_warnings(const Diagnostics& diagnostics, const std::string& source) {
  if (diagnostics.empty()) return;
  if (!quiet()) return diagnostics.print(std::cerr);
  std::size_t occurrences = 0;
  for (const Diagnostics::Warning& w : diagnostics.warnings()) occurrences += w.count;
  std::cerr << source << ": warning: " << count_of(occurrences, "warning") << " of "
            << count_of(diagnostics.warnings().size(), "kind") << " not shown (--quiet)\n";
}

// --- run_main's conventions, applied to every subcommand ------------------------------------

// Option groups are unnamed subcommands in CLI11; these are the named ones, recursively.
template <class F>
void for_each_subcommand(CLI::App& app, F&& f) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return !s->get_name().empty(); })) {
    f(*sub);
    for_each_subcommand(*sub, f);
  }
}

// CLI11 accepts "nan" and "inf" for floating options and says "Could not convert" for text
// in an integer one: every numeric option gets a check that runs first and says what it
// expects. The type comes from CLI11's type name ("INT", "UINT", "FLOAT").
void check_numbers(CLI::App& app) {
  for (CLI::App* group : app.get_subcommands([](CLI::App* s) { return s->get_name().empty(); })) check_numbers(*group);
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name().substr(0, opt->get_type_name().find(':'));
    if (type != "INT" && type != "UINT" && type != "FLOAT") continue;
    opt->transform(CLI::Validator(
        [type](std::string& text) -> std::string {
          if (type == "FLOAT") {
            double v = 0;
            return number_problem(parse_double(text, v), text);
          }
          std::string_view digits = text;
          if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
          long long v = 0;
          const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
          const bool whole = !digits.empty() && ptr == digits.data() + digits.size();
          if (ec == std::errc::result_out_of_range && whole) return "integer out of range " + quote_text(text);
          if (ec != std::errc() || !whole) return "expected an integer, found " + quote_text(text);
          if (type == "UINT" && v < 0) return "expected a non-negative integer, found " + quote_text(text);
          return {};
        },
        ""));
  }
}

// `lvbrt help [COMMAND...]` prints the help of lvbrt or of that subcommand.
void add_help_command(CLI::App& app) {
  auto topic = std::make_shared<std::vector<std::string>>();
  CLI::App* help = app.add_subcommand("help", "Show the help of lvbrt, or of COMMAND (e.g. 'lvbrt help bench lvb')");
  help->add_option("command", *topic, "Subcommand, and its subcommand");
  help->callback([&app, topic] {
    CLI::App* target = &app;
    std::string path = app.get_name();  // as --help shows it: argv[0]
    for (const std::string& name : *topic) {
      CLI::App* next = nullptr;
      for (CLI::App* sub : target->get_subcommands([](CLI::App*) { return true; }))
        if (sub->get_name() == name) next = sub;
      if (!next) throw UsageError("help: no command " + quote_text(name) + " (see lvbrt --help)");
      target = next;
      path += " " + name;
    }
    // Not target->help(): that prints the help of the subcommand being run (this one).
    std::cout << target->get_formatter()->make_help(target, path, CLI::AppFormatMode::Normal);
  });
}

// SIGINT, SIGTERM and SIGHUP are taken by one thread (blocked everywhere else, before any
// worker thread exists): it removes the temporary files of unfinished outputs and ends the
// process with 128 + the signal, e.g. 130 for Ctrl-C, whatever the other threads are doing.
void watch_for_interrupts() {
  sigset_t signals;
  sigemptyset(&signals);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, s);
  if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) return;
  std::thread([signals] {
    int signal = 0;
    while (sigwait(&signals, &signal) != 0) {
    }
    abandon_all_outputs();
    const char* erase = isatty(STDERR_FILENO) == 1 ? "\r\033[K" : "";
    const std::string message = std::string(erase) + "lvbrt: interrupted (" + strsignal(signal) + ")\n";
    (void)!::write(STDERR_FILENO, message.data(), message.size());
    ::_exit(128 + signal);
  }).detach();
}

// Results on stdout count as written only once flushed and closed without error (a full disk,
// /dev/full, NFS reporting on close). The descriptor is closed, not the FILE: libstdc++
// flushes std::cout (that is, stdout) once more at exit, which must find a valid FILE.
int finish_stdout() {
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  int error = errno;
  // EBADF alone: stdout was closed by the caller and nothing was written to it.
  const bool close_failed = ::close(STDOUT_FILENO) != 0 && errno != EBADF;
  if (!failed && !close_failed) return 0;
  if (!failed) error = errno;
  std::cerr << "lvbrt: error: cannot write to standard output: " << (error ? std::strerror(error) : "write error") << '\n';
  return 1;
}

}  // namespace

bool quiet() {
  // -q counts wherever it was given: before the subcommand or after it, also a subcommand's
  // own --quiet flag.
  for (const CLI::App* cmd = g_app; cmd != nullptr;) {
    const CLI::Option* flag = cmd->get_option_no_throw("--quiet");
    if (flag && flag->count() > 0) return true;
    const std::vector<const CLI::App*> parsed = cmd->get_subcommands([](const CLI::App* s) { return s->parsed(); });
    cmd = nullptr;
    for (const CLI::App* sub : parsed)
      if (!sub->get_name().empty()) cmd = sub;
  }
  return false;
}

std::string count_of(std::uint64_t n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

void add_scene_options(CLI::App& cmd, SceneArgs& args) {
  cmd.add_option("scene", args.scene, "Scene: " + supported_scene_formats())->required();
  cmd.add_option("--time,-t", args.time, "Animation time of the snapshot (seconds)")->capture_default_str();
  cmd.add_option("--detail", args.detail, "AFF detail level for 'i' includes (default 0)")->check(CLI::NonNegativeNumber);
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
  camera->add_option("--width", args.width, "Image width in pixels (alone: the height follows the aspect ratio)")
      ->check(CLI::Range(1, kMaxImageEdge));
  camera->add_option("--height", args.height, "Image height in pixels (alone: the width follows the aspect ratio)")
      ->check(CLI::Range(1, kMaxImageEdge));
}

void apply_image_size(const SceneArgs& args, const std::string& whose, int max_edge, int& width, int& height) {
  if (args.width && args.height) {
    width = *args.width;
    height = *args.height;
    return;
  }
  if (!args.width && !args.height) return;
  const bool width_given = args.width.has_value();
  const double given = width_given ? *args.width : *args.height;
  const double ratio = width_given ? double(height) / width : double(width) / height;
  const long derived = std::max(1L, std::lround(given * ratio));
  if (derived > max_edge)
    throw UsageError(std::string(width_given ? "--width " : "--height ") + std::to_string(int(given)) + ": keeping " + whose +
                     " " + std::to_string(width) + "x" + std::to_string(height) + " aspect ratio makes the " +
                     (width_given ? "height " : "width ") + std::to_string(derived) + ", more than " +
                     std::to_string(max_edge) + "; give both --width and --height");
  if (width_given) {
    width = *args.width;
    height = static_cast<int>(derived);
  } else {
    height = *args.height;
    width = static_cast<int>(derived);
  }
}

LoadedScene load(const SceneArgs& args) {
  check_scene_options(args, scene_format_of(args.scene));
  LoadOptions options;
  if (args.detail) options.detail_level = *args.detail;
  if (args.tessellation) options.tessellation = *args.tessellation;
  for (const std::string& p : args.texture_paths) options.texture_paths.emplace_back(p);
  for (const std::string& l : args.lights) options.extra_lights.push_back(parse_light(l));
  // Validate the camera options before spending time on loading.
  std::optional<Vec3d> from, at, up;
  if (!args.from.empty()) from = parse_vec3("--from", args.from);
  if (!args.at.empty()) at = parse_vec3("--at", args.at);
  if (!args.up.empty()) up = parse_vec3("--up", args.up);

  LoadedScene out;
  out.description = load_scene(args.scene, options, out.diagnostics);
  print_warnings(out.diagnostics, out.description.source);
  Stopwatch clock;
  out.scene = snapshot(out.description, args.time);
  out.snapshot_seconds = clock.seconds();

  Camera& cam = out.scene.camera;
  if (from) cam.from = *from;
  if (at) cam.at = *at;
  if (up) cam.up = *up;
  if (args.fov) cam.fov_y_deg = *args.fov;
  apply_image_size(args, "the camera's", kMaxImageEdge, cam.width, cam.height);
  if (length(cam.at - cam.from) == 0) throw UsageError("--from/--at: the eye and the target coincide");
  if (length(cross(cam.at - cam.from, cam.up)) == 0) throw UsageError("--up: parallel to the view direction");
  return out;
}

void refuse_if_given(const CLI::App& cmd, const std::vector<std::string>& options, const std::string& reason) {
  for (const std::string& name : options)
    if (cmd.count(name) > 0) throw UsageError(name + ": " + reason);
}

WorkerThreads::WorkerThreads(int requested)
    : count_(requested > 0 ? requested : tbb::info::default_concurrency()),
      limit_(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(count_)),
      arena_(count_) {}

int run_main(CLI::App& app, int argc, char** argv) {
  add_help_command(app);
  g_app = &app;
  const auto common = [](CLI::App& cmd) {
    check_numbers(cmd);
    // A subcommand with its own --quiet keeps it; quiet() reads either.
    if (!cmd.get_option_no_throw("--quiet") && !cmd.get_option_no_throw("-q"))
      cmd.add_flag("-q,--quiet")->description("No progress output; warnings reduced to one line");
  };
  common(app);
  for_each_subcommand(app, common);
  watch_for_interrupts();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return finish_stdout();
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return finish_stdout();
  } catch (const CLI::CallForVersion& e) {
    app.exit(e);
    return finish_stdout();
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
  } catch (const OutputError& e) {
    std::cerr << "lvbrt: error: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "lvbrt: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lvbrt: internal error: " << e.what() << '\n';
    return 1;
  }
  return finish_stdout();
}

}  // namespace lvbrt::cli
