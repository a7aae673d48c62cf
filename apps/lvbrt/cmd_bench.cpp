// `lvbrt bench accel SCENE`: our kd-tree against Embree on the same triangles, rays and threads.

#include <tbb/parallel_for.h>

#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/render/ray_sets.h"
#include "progress.h"

namespace lvbrt::cli {
namespace {

struct BenchArgs {
  SceneArgs scene;
  KdArgs kd;
  int threads = 0;
  int repeats = 3;
  std::size_t random_rays = 1000000;
  bool json = false;
  bool cpu_time = false;
  bool single_ray = false;  // kd-tree side one ray at a time (no packets), as the per-ray API
  std::string dump;  // file for every query result (identity checks across versions)
};

// Writes the raw results so that two builds can be compared byte for byte (cmp).
void dump_results(OutputFile& out, std::span<const RayHit> camera, std::span<const std::uint8_t> shadow,
                  std::span<const RayHit> random) {
  const auto bytes = [](auto span) {
    return std::string_view(reinterpret_cast<const char*>(span.data()), span.size_bytes());
  };
  out.write(bytes(camera));
  out.write(bytes(shadow));
  out.write(bytes(random));
}

// CPU seconds used by the whole process (all threads) so far.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// Best of `repeats` times of `work`, which traces `count` rays: wall time, or CPU time of the
// process (steadier than wall time when other jobs share the cores).
// `step` counts every timed run, for the progress line.
template <class Work>
double best_mrays(int repeats, bool cpu_time, std::size_t count, const std::function<void()>& step, Work&& work) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    const double cpu0 = process_cpu_seconds();
    work();
    best = std::min(best, cpu_time ? process_cpu_seconds() - cpu0 : clock.seconds());
    step();
  }
  return count / best / 1e6;
}

void run_accel_measurements(const BenchArgs& args, const Scene& scene, const std::vector<TriangleVertices>& triangles,
                            const KdTreeConfig& config, int threads, OutputFile* dump, Outputs& outputs) {
  // Builds (two per repeat), then three ray sets on two engines.
  Progress progress("bench accel");
  const std::uint64_t steps = static_cast<std::uint64_t>(args.repeats) * (2 + 3 * 2);
  std::uint64_t done = 0;
  const std::function<void()> step = [&] { progress.update(++done, steps); };

  // Builds, best of the repeats for both.
  KdTree tree;
  double kd_build = 1e300, embree_build = 1e300;
  std::unique_ptr<EmbreeScene> embree;
  for (int r = 0; r < args.repeats; ++r) {
    tree = KdTree::build(triangles, config);
    kd_build = std::min(kd_build, tree.stats().build_seconds);
    step();
    embree = std::make_unique<EmbreeScene>(triangles, threads);
    embree_build = std::min(embree_build, embree->build_seconds());
    step();
  }

  const std::vector<Ray> camera = camera_rays(scene.camera);
  std::vector<RayHit> hits(camera.size());
  tree.intersect(camera, hits);
  const std::vector<Ray> shadow = shadow_rays(camera, hits, scene.lights);
  const std::vector<Ray> random = random_rays(scene.bounds(), args.random_rays, 1);

  struct Row {
    const char* name;
    std::size_t rays;
    double ours, embree;
  };
  std::vector<Row> rows;
  std::vector<RayHit> out(std::max(camera.size(), random.size()));
  std::vector<std::uint8_t> blocked(shadow.size());
  // The kd-tree's batch queries (packets), or with --single-ray its per-ray queries in parallel.
  const auto kd_intersect = [&](std::span<const Ray> rays, std::span<RayHit> o) {
    if (!args.single_ray) return tree.intersect(rays, o);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) o[i] = tree.intersect(rays[i]);
    });
  };
  const auto kd_occluded = [&](std::span<const Ray> rays, std::span<std::uint8_t> o) {
    if (!args.single_ray) return tree.occluded(rays, o);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) o[i] = tree.occluded(rays[i]) ? 1 : 0;
    });
  };
  const auto closest = [&](const char* name, const std::vector<Ray>& rays) {
    std::span<RayHit> o(out.data(), rays.size());
    rows.push_back({name, rays.size(), best_mrays(args.repeats, args.cpu_time, rays.size(), step, [&] { kd_intersect(rays, o); }),
                    best_mrays(args.repeats, args.cpu_time, rays.size(), step, [&] { embree->intersect(rays, o); })});
  };
  closest("camera", camera);
  rows.push_back({"shadow", shadow.size(),
                  best_mrays(args.repeats, args.cpu_time, shadow.size(), step, [&] { kd_occluded(shadow, blocked); }),
                  best_mrays(args.repeats, args.cpu_time, shadow.size(), step, [&] { embree->occluded(shadow, blocked); })});
  closest("random", random);

  if (dump) {
    std::vector<RayHit> random_hits(random.size());
    kd_intersect(random, random_hits);
    kd_occluded(shadow, blocked);
    dump_results(*dump, hits, blocked, random_hits);
  }
  outputs.commit_all();
  progress.finish();

  if (args.json) {
    nlohmann::json j = json_document("lvbrt.bench.accel", 1);
    j.update({{"scene", scene.source}, {"threads", threads}, {"triangles", triangles.size()},
              {"kd_preset", args.kd.preset}, {"build_seconds", {{"kdtree", kd_build}, {"embree", embree_build}}},
              {"leaves", tree.stats().leaves}, {"repeats", args.repeats}, {"cpu_time", args.cpu_time},
              {"host", host_json()}});
    for (const Row& r : rows)
      j["mrays_per_second"][r.name] = {{"rays", r.rays}, {"kdtree", r.ours}, {"embree", r.embree}, {"ratio", r.ours / r.embree}};
    write_stdout(j.dump(2) + '\n');
    return;
  }
  std::FILE* report = outputs.report();
  std::fprintf(report, "%s: %zu triangles, %s, kd preset '%s' (%zu leaves)\n", scene.source.c_str(), triangles.size(),
               count_of(static_cast<std::uint64_t>(threads), "thread").c_str(), args.kd.preset.c_str(), tree.stats().leaves);
  std::fprintf(report, "%-8s %12s %12s %12s %8s\n", "", "rays", "kd-tree", "Embree", "ratio");
  std::fprintf(report, "%-8s %12s %10.3f s %10.3f s %8.2f\n", "build", "", kd_build, embree_build, embree_build / kd_build);
  for (const Row& r : rows)
    std::fprintf(report, "%-8s %12zu %6.2f Mray/s %6.2f Mray/s %8.2f\n", r.name, r.rays, r.ours, r.embree, r.ours / r.embree);
  std::fprintf(report, "ratio = kd-tree speed / Embree speed (best of %d runs each, %s time)\n", args.repeats,
               args.cpu_time ? "CPU" : "wall");
}

void run_accel(const BenchArgs& args) {
  const KdTreeConfig config = kd_config(args.kd);  // an unknown preset fails before loading
  WorkerThreads workers(args.threads);
  const int threads = workers.count();
  Outputs outputs;
  OutputFile* dump = args.dump.empty() ? nullptr : &outputs.add("--dump", args.dump);
  if (args.json && dump && dump->is_stdout()) throw UsageError("--dump -: standard output carries --json's report; name a file");
  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  workers.run([&] { run_accel_measurements(args, scene, triangles, config, threads, dump, outputs); });
}

}  // namespace

void register_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks against peers");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* accel = bench->add_subcommand("accel", "kd-tree vs Embree: build time and Mrays/s on camera, shadow and random rays");
  add_scene_options(*accel, args->scene);
  add_kd_options(*accel, args->kd);
  accel->add_option("--threads", args->threads, "Worker threads for both engines, used as given (default: all cores)")->check(CLI::Range(1, 1024));
  accel->add_option("--repeats", args->repeats, "Runs per measurement; the best is reported")->check(CLI::Range(1, 100))->capture_default_str();
  accel->add_option("--random-rays", args->random_rays, "Number of random rays")->check(CLI::Range(1, 100000000))->capture_default_str();
  accel->add_flag("--json", args->json, "Print JSON on stdout");
  accel->add_flag("--single-ray", args->single_ray, "kd-tree: trace one ray at a time (the per-ray API) instead of the batch packets");
  accel->add_flag("--cpu-time", args->cpu_time, "Rays per CPU second of the process instead of per wall second (for busy machines)");
  accel->add_option("--dump", args->dump, "Write every kd-tree query result (camera hits, shadow flags, random hits) to FILE (- for stdout)");
  accel->callback([args] { run_accel(*args); });
  register_bench_lvb(*bench);
}

}  // namespace lvbrt::cli
