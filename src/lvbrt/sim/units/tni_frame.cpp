#include "lvbrt/sim/units/tni_frame.h"

#include <deque>
#include <stdexcept>

#include "lvbrt/accel/kdtree_traverse_common.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/lvb/shadow_ray.h"
#include "lvbrt/scene/pinhole.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/units/scene_image.h"
#include "lvbrt/sim/units/tni_machine.h"

namespace lvbrt::sim {
namespace {

constexpr std::uint64_t kShadowTag = std::uint64_t{1} << 63;  // tag = kShadowTag | pixel * lights + light

// The ray generator and the shader of one frame: camera rays in pixel order, the shadow tests
// of every primary hit (one per light, in light order) through the Shadow Culling Unit, and
// the checks against the software kd-tree.
class FrameFeed final : public RayFeed {
 public:
  FrameFeed(const Scene& scene, const KdTree& tree, const LvbTable* lvb, const TniConfig& config,
            const FrameOptions& options, FrameResult& out)
      : scene_(scene), tree_(tree), lvb_(lvb), config_(config), options_(options), out_(out),
        pinhole_(camera_of(scene, config)),
        pixels_(std::uint64_t{config.frame.width} * config.frame.height),
        lights_(scene.lights.size()),
        hits_(pixels_) {
    if (out_.lights.empty()) out_.lights.assign(lights_, {});
  }

  /// The primary pass; with `interleaved`, each hit's shadow rays join as it is shaded.
  void begin_primary(bool interleaved) {
    phase_ = Phase::kPrimary;
    interleaved_ = interleaved;
  }
  /// The shadow pass of a two-pass schedule (or a separate shadow-only run): every hit's tests.
  void begin_shadow() {
    phase_ = Phase::kShadow;
    cursor_pixel_ = 0;
    cursor_light_ = 0;
  }
  /// Results of another feed's primary pass (a separate shadow-only run).
  void take_hits(const FrameFeed& other) { hits_ = other.hits_; }
  /// Nothing left to pull in this phase (the machine may still hold rays).
  bool drained() const {
    if (phase_ == Phase::kPrimary) return next_pixel_ == pixels_ && queued_.empty();
    return cursor_pixel_ == pixels_;
  }
  std::uint64_t finished_rays() const { return finished_; }
  std::uint64_t expected_rays() const { return pixels_ * (1 + lights_); }

  bool pull(MachineRay& out) override {
    if (!queued_.empty()) {  // interleaved shadow rays first
      out = queued_.front();
      queued_.pop_front();
      return true;
    }
    if (phase_ == Phase::kPrimary) {
      if (next_pixel_ == pixels_ || interleaved_wait()) return false;
      out.ray = camera_ray(next_pixel_);
      out.kind = RayKind::kClosest;
      out.tag = next_pixel_++;
      ++out_.primary_rays;
      return true;
    }
    // The shadow pass: the next test that needs a ray.
    while (cursor_pixel_ < pixels_) {
      const std::uint64_t p = cursor_pixel_;
      const std::size_t l = cursor_light_;
      if (++cursor_light_ == lights_) cursor_light_ = 0, ++cursor_pixel_;
      if (!hits_[p].hit()) continue;
      if (test(p, l, out)) return true;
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
      const std::uint64_t p = r.tag;
      hits_[p] = r.hit;
      out_.primary_hits += r.hit.hit();
      if (options_.verify) verify_primary(p, r.hit);
      if (interleaved_ && r.hit.hit())
        for (std::size_t l = 0; l < lights_; ++l) {
          MachineRay m;
          if (test(p, l, m)) queued_.push_back(m);
        }
      return;
    }
    if (options_.verify) verify_shadow(r);
  }

 private:
  enum class Phase { kPrimary, kShadow };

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
  // In interleaved mode the dispatcher takes a new primary only when no shadow ray waits
  // (those have priority); nothing else holds primaries back.
  bool interleaved_wait() const { return false; }

  // The Shadow Culling Unit on test (pixel p, light l): false when no ray is traced (culled in
  // paper mode, or a light behind the surface when those are skipped); otherwise the ray.
  bool test(std::uint64_t p, std::size_t l, MachineRay& out) {
    const RayHit& hit = hits_[p];
    const HitGeometry g = hit_geometry(scene_, camera_ray(p), hit);
    const HitToLight to = toward_light(g, Vec3f(scene_.lights[l].position));
    LightCulling& c = out_.lights[l];
    ++c.tests, c.facing_away += !to.faces_light;
    if (config_.frame.skip_backfacing_lights && !to.faces_light) return false;
    out.ray = to.ray;
    out.tag = kShadowTag | (p * lights_ + l);
    out.kind = RayKind::kAny;
    const bool culled = options_.lvb != LvbMode::kOff && hit.leaf != kNoHit && !lvb_->bit(hit.leaf, l);
    if (culled) {
      ++c.culled, c.culled_facing += to.faces_light;
      if (options_.lvb == LvbMode::kPaper) return false;
      out.kind = RayKind::kLeafOnly;
      out.leaf = hit.leaf;
      ++c.leaf_only, ++out_.leaf_only_rays;
      return true;
    }
    ++c.shadow_rays, ++out_.shadow_rays;
    return true;
  }

  void verify_primary(std::uint64_t p, const RayHit& got) {
    ++out_.verified;
    const RayHit want = tree_.intersect(camera_ray(p));
    const bool same = want.hit() == got.hit() && (!want.hit() || (want.triangle == got.triangle && want.t == got.t &&
                                                                   want.u == got.u && want.v == got.v && want.leaf == got.leaf));
    out_.primary_mismatches += !same;
  }

  void verify_shadow(const MachineResult& r) {
    ++out_.verified;
    const std::uint64_t index = r.tag & ~kShadowTag;
    const std::uint64_t p = index / lights_;
    const std::size_t l = index % lights_;
    const HitGeometry g = hit_geometry(scene_, camera_ray(p), hits_[p]);
    const lvbrt::Ray ray = toward_light(g, Vec3f(scene_.lights[l].position)).ray;
    bool want;
    if (r.kind == RayKind::kLeafOnly) {
      const std::uint32_t node = tree_.leaves()[hits_[p].leaf].node;
      want = kd_detail::any_hit_in_leaf(tree_, ray, WatertightRay(ray), node);
    } else {
      want = tree_.occluded(ray);
    }
    out_.shadow_mismatches += want != r.blocked;
  }

  const Scene& scene_;
  const KdTree& tree_;
  const LvbTable* lvb_;
  const TniConfig& config_;
  const FrameOptions& options_;
  FrameResult& out_;
  Pinhole pinhole_;
  std::uint64_t pixels_;
  std::size_t lights_;
  std::vector<RayHit> hits_;  // per pixel, from the primary pass
  Phase phase_ = Phase::kPrimary;
  bool interleaved_ = false;
  std::uint64_t next_pixel_ = 0;
  std::uint64_t cursor_pixel_ = 0;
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
  const Cycle primary_end = machine.now();
  if (!interleaved) {
    out.passes.push_back({"primary", primary_end, out.primary_rays});
    feed.begin_shadow();
    machine.run(feed);
    const Cycle end = machine.now();
    out.passes.push_back({"shadow", end - primary_end, out.shadow_rays + out.leaf_only_rays});
    out.all_cycles = end;
    out.shadow_cycles = end - primary_end;
    out.stats = machine.finish();
  } else {
    out.passes.push_back({"primary and shadow", primary_end, out.primary_rays + out.shadow_rays + out.leaf_only_rays});
    out.all_cycles = primary_end;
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

nlohmann::json to_json(const FrameResult& r) {
  nlohmann::json j;
  for (const PassResult& p : r.passes) j["passes"].push_back({{"name", p.name}, {"cycles", p.cycles}, {"rays", p.rays}});
  j["cycles"] = {{"all", r.all_cycles}, {"shadow", r.shadow_cycles}};
  j["ms"] = {{"all", r.ms_all()}, {"shadow", r.ms_shadow()}};
  j["rays"] = {{"primary", r.primary_rays}, {"primary_hits", r.primary_hits}, {"shadow", r.shadow_rays},
               {"leaf_only", r.leaf_only_rays}};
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
  if (r.verified) j["verify"] = {{"rays", r.verified}, {"primary_mismatches", r.primary_mismatches},
                                 {"shadow_mismatches", r.shadow_mismatches}};
  j["host"] = {{"seconds", r.host_seconds}, {"engine_steps", r.engine_steps}, {"engine_ticks", r.engine_ticks}};
  j["stats"] = r.stats;
  return j;
}

}  // namespace lvbrt::sim
