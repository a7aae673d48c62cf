#include "lvbrt/sim/units/tni_frame.h"

#include <deque>
#include <stdexcept>

#include "lvbrt/accel/kdtree_traverse_common.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/lvb/hit_rays.h"
#include "lvbrt/scene/pinhole.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/units/scene_image.h"
#include "lvbrt/sim/units/tni_machine.h"

namespace lvbrt::sim {
namespace {

constexpr std::uint64_t kShadowTag = std::uint64_t{1} << 63;  // tag = kShadowTag | pixel * lights + light

// The ray generator and the shader of one frame: camera rays in pixel order, with
// max_depth > 0 the reflection and refraction rays of each generation's hits (the renderer's
// own rules, lvb/hit_rays.h), the shadow tests of every hit (one per light, in light order)
// through the Shadow Culling Unit, and the checks against the software kd-tree.
//
// Every closest-hit ray is an entry of paths_ (the pixels' camera rays first, then each
// generation's rays after the one before); its tag is its index, and its result fills the
// entry. A shadow ray's tag is kShadowTag | (entry * lights + light).
class FrameFeed final : public RayFeed {
 public:
  FrameFeed(const Scene& scene, const KdTree& tree, const LvbTable* lvb, const TniConfig& config,
            const FrameOptions& options, FrameResult& out)
      : scene_(scene), tree_(tree), lvb_(lvb), config_(config), options_(options), out_(out),
        pinhole_(camera_of(scene, config)),
        pixels_(std::uint64_t{config.frame.width} * config.frame.height),
        lights_(scene.lights.size()) {
    if (out_.lights.empty()) out_.lights.assign(lights_, {});
  }

  /// The primary pass (generation 0); with `interleaved`, each hit's shadow rays and
  /// secondary rays join as it is shaded, so this pass is the whole frame.
  void begin_primary(bool interleaved) {
    interleaved_ = interleaved;
    phase_ = Phase::kClosest;
    paths_.reserve(pixels_);
    for (std::uint64_t p = 0; p < pixels_; ++p) paths_.push_back({camera_ray(p), Rgb{1, 1, 1}, RayHit{}, 0});
    generation_end_ = pixels_;
    cursor_ = 0;
  }
  /// The next reflection/refraction generation of a two-pass schedule: false when there is
  /// none (the depth limit, or no hit spawns a ray).
  bool begin_generation() {
    const std::uint64_t begin = generation_begin_, end = generation_end_;
    if (paths_.empty() || paths_[begin].depth >= config_.frame.max_depth) return false;
    for (std::uint64_t i = begin; i < end; ++i) spawn(i, false);
    generation_begin_ = end;
    generation_end_ = paths_.size();
    cursor_ = end;
    phase_ = Phase::kClosest;
    return generation_end_ > generation_begin_;
  }
  /// The shadow pass of a two-pass schedule (or a separate shadow-only run): every hit's tests.
  void begin_shadow() {
    phase_ = Phase::kShadow;
    cursor_ = 0;
    cursor_light_ = 0;
  }
  /// Results of another feed's closest-hit passes (a separate shadow-only run).
  void take_hits(const FrameFeed& other) { paths_ = other.paths_; }
  /// Nothing left to pull in this phase (the machine may still hold rays).
  bool drained() const {
    if (phase_ == Phase::kClosest) return cursor_ == generation_end_ && queued_.empty();
    return cursor_ == paths_.size();
  }
  std::uint64_t expected_rays() const { return std::max<std::uint64_t>(paths_.size(), pixels_) * (1 + lights_); }

  bool pull(MachineRay& out) override {
    if (!queued_.empty()) {  // interleaved shadow and secondary rays first
      out = queued_.front();
      queued_.pop_front();
      return true;
    }
    if (phase_ == Phase::kClosest) {
      if (cursor_ == generation_end_) return false;
      out = closest_ray(cursor_++);
      return true;
    }
    // The shadow pass: the next test that needs a ray.
    while (cursor_ < paths_.size()) {
      const std::uint64_t i = cursor_;
      const std::size_t l = cursor_light_;
      if (++cursor_light_ == lights_) cursor_light_ = 0, ++cursor_;
      if (!paths_[i].hit.hit()) continue;
      if (test(i, l, out)) return true;
    }
    return false;
  }

  void finished(const MachineResult& r, Cycle now) override {
    (void)now;
    ++finished_;
    out_.trv_passes += r.trv_passes;
    out_.list_passes += r.list_passes;
    out_.ist_passes += r.ist_passes;
    out_.restarts += r.restarts;
    if (options_.progress && (finished_ & 0xffff) == 0) options_.progress(finished_, expected_rays());
    if (!(r.tag & kShadowTag)) {
      const std::uint64_t i = r.tag;
      paths_[i].hit = r.hit;
      (paths_[i].depth == 0 ? out_.primary_hits : out_.secondary_hits) += r.hit.hit();
      if (options_.verify) verify_closest(i, r.hit);
      if (interleaved_ && r.hit.hit()) {
        for (std::size_t l = 0; l < lights_; ++l) {
          MachineRay m;
          if (test(i, l, m)) queued_.push_back(m);
        }
        const std::uint64_t first = paths_.size();
        spawn(i, true);
        for (std::uint64_t k = first; k < paths_.size(); ++k) queued_.push_back(closest_ray(k));
      }
      return;
    }
    if (options_.verify) verify_shadow(r);
  }

 private:
  enum class Phase { kClosest, kShadow };
  struct Path {  // a closest-hit ray of some generation and, once traced, its hit
    lvbrt::Ray ray;
    Rgb weight;
    RayHit hit;
    std::uint32_t depth;
  };

  static Camera camera_of(const Scene& scene, const TniConfig& config) {
    Camera c = scene.camera;
    c.width = static_cast<int>(config.frame.width);
    c.height = static_cast<int>(config.frame.height);
    return c;
  }
  lvbrt::Ray camera_ray(std::uint64_t p) const {
    const std::uint64_t w = config_.frame.width;
    return pinhole_.ray(static_cast<double>(p % w) + 0.5, static_cast<double>(p / w) + 0.5);
  }
  MachineRay closest_ray(std::uint64_t i) {
    MachineRay m;
    m.ray = paths_[i].ray;
    m.kind = RayKind::kClosest;
    m.tag = i;
    ++(paths_[i].depth == 0 ? out_.primary_rays : out_.secondary_rays);
    return m;
  }

  // Appends the reflection and refraction rays of entry i's hit, as the renderer makes them
  // (a depth limit of max_depth; `interleaved` makes the check here, a two-pass schedule per
  // generation).
  void spawn(std::uint64_t i, bool check_depth) {
    const Path& p = paths_[i];
    if (!p.hit.hit() || (check_depth && p.depth >= config_.frame.max_depth)) return;
    const Material& m = scene_.material_of(p.hit.triangle);
    if (!(max_component(m.specular) > 0) && !(m.transmittance > 0)) return;
    const SecondaryRays next = secondary_rays(m, hit_geometry(scene_, p.ray, p.hit), p.ray.dir, p.weight, kMinWeight);
    const Path copy = p;  // push_back may move paths_
    if (next.refraction) paths_.push_back({next.refraction->ray, next.refraction->weight, RayHit{}, copy.depth + 1});
    if (next.reflection) paths_.push_back({next.reflection->ray, next.reflection->weight, RayHit{}, copy.depth + 1});
  }

  // The Shadow Culling Unit on test (entry i, light l): false when no ray is traced (culled in
  // paper mode, or a light behind the surface when those are skipped); otherwise the ray.
  bool test(std::uint64_t i, std::size_t l, MachineRay& out) {
    const Path& p = paths_[i];
    const HitGeometry g = hit_geometry(scene_, p.ray, p.hit);
    const HitToLight to = toward_light(g, Vec3f(scene_.lights[l].position));
    LightCulling& c = out_.lights[l];
    ++c.tests, c.facing_away += !to.faces_light;
    if (config_.frame.skip_backfacing_lights && !to.faces_light) return false;
    out.ray = to.ray;
    out.tag = kShadowTag | (i * lights_ + l);
    out.kind = RayKind::kAny;
    const bool culled = options_.lvb != LvbMode::kOff && p.hit.leaf != kNoHit && !lvb_->bit(p.hit.leaf, l);
    if (culled) {
      ++c.culled, c.culled_facing += to.faces_light;
      if (options_.lvb == LvbMode::kPaper) return false;
      out.kind = RayKind::kLeafOnly;
      out.leaf = p.hit.leaf;
      ++c.leaf_only, ++out_.leaf_only_rays;
      return true;
    }
    ++c.shadow_rays, ++out_.shadow_rays;
    return true;
  }

  void verify_closest(std::uint64_t i, const RayHit& got) {
    ++out_.verified;
    const RayHit want = tree_.intersect(paths_[i].ray);
    const bool same = want.hit() == got.hit() && (!want.hit() || (want.triangle == got.triangle && want.t == got.t &&
                                                                   want.u == got.u && want.v == got.v && want.leaf == got.leaf));
    out_.closest_mismatches += !same;
  }

  void verify_shadow(const MachineResult& r) {
    ++out_.verified;
    const std::uint64_t index = r.tag & ~kShadowTag;
    const Path& p = paths_[index / lights_];
    const std::size_t l = index % lights_;
    const lvbrt::Ray ray = toward_light(hit_geometry(scene_, p.ray, p.hit), Vec3f(scene_.lights[l].position)).ray;
    bool want;
    if (r.kind == RayKind::kLeafOnly) {
      const std::uint32_t node = tree_.leaves()[p.hit.leaf].node;
      want = kd_detail::any_hit_in_leaf(tree_, ray, WatertightRay(ray), node);
    } else {
      want = tree_.occluded(ray);
    }
    out_.shadow_mismatches += want != r.blocked;
  }

  // The renderer's default (RenderOptions::min_weight): secondary rays below it are not traced.
  static constexpr float kMinWeight = 1.0f / 256.0f;

  const Scene& scene_;
  const KdTree& tree_;
  const LvbTable* lvb_;
  const TniConfig& config_;
  const FrameOptions& options_;
  FrameResult& out_;
  Pinhole pinhole_;
  std::uint64_t pixels_;
  std::size_t lights_;
  std::vector<Path> paths_;
  std::uint64_t generation_begin_ = 0, generation_end_ = 0;
  Phase phase_ = Phase::kClosest;
  bool interleaved_ = false;
  std::uint64_t cursor_ = 0;
  std::size_t cursor_light_ = 0;
  std::deque<MachineRay> queued_;
  std::uint64_t finished_ = 0;
};

// One simulated machine: the memory system, the scene image and the units.
struct Machine {
  MemorySystem memory;
  SceneImage image;
  TniMachine units;
  Machine(const TniConfig& config, const KdTree& tree, FrameFeed& feed, bool read_lvb_headers, std::uint32_t header_words)
      : memory(config.memory),
        image(tree, config.ist.triangle_bytes, header_words),
        units(memory, config, tree, image, feed, read_lvb_headers) {}

  Cycle now() const { return memory.core_clock().cycle_at_or_after(memory.engine().now()); }
  // Runs until the feed has nothing left for this phase and no ray is in flight.
  void run(FrameFeed& feed) {
    units.feed_changed(now());
    memory.engine().run([&] { return feed.drained() && units.idle(); });
  }
  nlohmann::json finish() {
    memory.finalize(memory.engine().now());
    return memory.stats().to_json();
  }
};

}  // namespace

FrameResult simulate_frame(const Scene& scene, const KdTree& tree, const LvbTable* lvb, const TniConfig& config,
                           const FrameOptions& options) {
  if (options.lvb != LvbMode::kOff) {
    if (!lvb) throw std::invalid_argument("simulate_frame: LVB on needs the light visibility bits");
    if (lvb->leaf_count() != tree.leaves().size() || lvb->light_count() != scene.lights.size())
      throw std::invalid_argument("simulate_frame: the light visibility bits are for another tree or light set");
  }
  FrameResult out;
  out.core_mhz = config.memory.core_mhz;
  Stopwatch watch;
  // Closest rays read their leaf's bits from a header when they do not fit the leaf node.
  const bool headers = options.lvb != LvbMode::kOff &&
                       (config.lvb.storage == LvbStorage::kListHeader || scene.lights.size() > 8);
  const auto header_words = static_cast<std::uint32_t>(headers ? (scene.lights.size() + 31) / 32 : 0);
  FrameFeed feed(scene, tree, lvb, config, options, out);
  Machine machine(config, tree, feed, headers, header_words);
  machine.units.record_accesses(options.trace);
  const bool interleaved = config.frame.schedule == Schedule::kInterleaved;
  feed.begin_primary(interleaved);
  machine.run(feed);
  Cycle end = machine.now();
  if (!interleaved) {
    out.passes.push_back({"primary", end, out.primary_rays});
    // Each reflection/refraction generation is a closest-hit pass of its own.
    for (std::uint32_t depth = 1; feed.begin_generation(); ++depth) {
      const Cycle begin = end;
      const std::uint64_t rays = out.secondary_rays;
      machine.run(feed);
      end = machine.now();
      out.passes.push_back({"reflection/refraction " + std::to_string(depth), end - begin, out.secondary_rays - rays});
    }
    const Cycle shadow_begin = end;
    feed.begin_shadow();
    machine.run(feed);
    end = machine.now();
    out.passes.push_back({"shadow", end - shadow_begin, out.shadow_rays + out.leaf_only_rays});
    out.all_cycles = end;
    out.shadow_cycles = end - shadow_begin;
    out.stats = machine.finish();
  } else {
    out.passes.push_back({"all rays", end, out.primary_rays + out.secondary_rays + out.shadow_rays + out.leaf_only_rays});
    out.all_cycles = end;
    out.stats = machine.finish();
    // "shadow" from a run of the shadow rays alone, on a fresh machine (tni-simulator.md §2.4);
    // its counts (the same tests again) go to a scratch result.
    FrameResult scratch;
    FrameOptions quiet = options;
    quiet.verify = false;
    quiet.progress = nullptr;
    FrameFeed shadows(scene, tree, lvb, config, quiet, scratch);
    shadows.take_hits(feed);
    Machine separate(config, tree, shadows, headers, header_words);
    shadows.begin_shadow();
    separate.run(shadows);
    out.shadow_cycles = separate.now();
    out.passes.push_back({"shadow (separate run)", out.shadow_cycles, scratch.shadow_rays + scratch.leaf_only_rays});
    out.stats["shadow_run"] = separate.finish();
  }
  out.host_seconds = watch.seconds();
  out.engine_steps = machine.memory.engine().steps();
  out.engine_ticks = machine.memory.engine().ticks();
  return out;
}

std::uint64_t frame_host_bytes(const TniConfig& config, std::size_t lights) {
  (void)lights;  // shadow rays are generated as they are dispatched, never stored
  const std::uint64_t pixels = std::uint64_t{config.frame.width} * config.frame.height;
  std::uint64_t per_pixel = 1, generation = 1;
  for (std::uint32_t d = 0; d < config.frame.max_depth && per_pixel < 64; ++d) per_pixel += generation *= 2;
  per_pixel = std::min<std::uint64_t>(per_pixel, 64);
  constexpr std::uint64_t kPathBytes = 80, kRayStateBytes = 1024;  // a Path entry; a pooled ray (its walk's stack)
  return config.memory.host_bytes() + std::uint64_t{config.memory.units[0].count} * config.trv.ray_slots * kRayStateBytes +
         pixels * per_pixel * kPathBytes;
}

nlohmann::json to_json(const FrameResult& r) {
  nlohmann::json j;
  for (const PassResult& p : r.passes) j["passes"].push_back({{"name", p.name}, {"cycles", p.cycles}, {"rays", p.rays}});
  j["cycles"] = {{"all", r.all_cycles}, {"shadow", r.shadow_cycles}};
  j["ms"] = {{"all", r.ms_all()}, {"shadow", r.ms_shadow()}};
  j["rays"] = {{"primary", r.primary_rays},     {"primary_hits", r.primary_hits},
               {"secondary", r.secondary_rays}, {"secondary_hits", r.secondary_hits},
               {"shadow", r.shadow_rays},       {"leaf_only", r.leaf_only_rays}};
  for (std::size_t l = 0; l < r.lights.size(); ++l) {
    const LightCulling& c = r.lights[l];
    j["lights"].push_back({{"light", l},
                           {"tests", c.tests},
                           {"facing_away", c.facing_away},
                           {"culled", c.culled},
                           {"culled_facing", c.culled_facing},
                           {"shadow_rays", c.shadow_rays},
                           {"leaf_only", c.leaf_only}});
  }
  j["unit_passes"] = {{"trv", r.trv_passes}, {"list", r.list_passes}, {"ist", r.ist_passes}, {"restarts", r.restarts}};
  if (r.verified) j["verify"] = {{"rays", r.verified}, {"closest_mismatches", r.closest_mismatches},
                                 {"shadow_mismatches", r.shadow_mismatches}};
  j["host"] = {{"seconds", r.host_seconds}, {"engine_steps", r.engine_steps}, {"engine_ticks", r.engine_ticks}};
  j["stats"] = r.stats;
  return j;
}

}  // namespace lvbrt::sim
