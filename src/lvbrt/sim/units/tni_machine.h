#pragma once
// The T&I engine's units (tni-simulator.md §2.1): the ray dispatcher, the traversal (TRV),
// list (LIST) and intersection (IST) units wired TRV i -> LIST (i mod lists) -> IST
// (same index mod ists) -> TRV i, and the shader's end of the output FIFO. Every unit reaches
// memory only through its own L1 + RAB of the memory system (it owns and ticks that L1),
// the L2 of its type and the DRAM. The functional work is the software renderer's: a TRV
// pass is a step of KdWalk on the node it fetched, an IST pass the watertight test of the
// triangle it fetched, through the same closest-hit state, so every ray's answer equals the
// software kd-tree's bit for bit (docs/sim.md "Units").
//
// One component runs all units: each unit keeps the earliest cycle it has work in a
// DueCalendar (slot 0 the dispatcher, 1.. the units in memory-system order, last the shader),
// and a tick visits only the due ones, in slot order. Every hand-over between units is
// visible one cycle or more after it is made, so the visiting order within a cycle cannot
// change the result.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_traverse_common.h"
#include "lvbrt/accel/kdtree_walk.h"
#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/due_calendar.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/memsys/trace.h"
#include "lvbrt/sim/units/scene_image.h"
#include "lvbrt/sim/units/tni_config.h"

namespace lvbrt::sim {

enum class RayKind : std::uint8_t {
  kClosest,   ///< the closest hit (primary, secondary rays)
  kAny,       ///< any hit on [tmin, tmax] (shadow rays)
  kLeafOnly,  ///< any hit among one leaf's own triangles (exact LVB's test for a bit 0): LIST and IST only
};

/// A ray handed to the dispatcher.
struct MachineRay {
  Ray ray;
  RayKind kind = RayKind::kClosest;
  std::uint32_t leaf = 0;  ///< kLeafOnly: the leaf id whose triangles are tested
  std::uint64_t tag = 0;   ///< the feed's name for the ray, returned with its result
};

/// A finished ray as the shader receives it.
struct MachineResult {
  std::uint64_t tag = 0;
  RayKind kind = RayKind::kClosest;
  RayHit hit;            ///< kClosest: the closest hit (t = tmax on a miss), its leaf the one whose bits it carries
  bool blocked = false;  ///< kAny, kLeafOnly
  std::uint32_t trv_passes = 0, list_passes = 0, ist_passes = 0, restarts = 0;
  Cycle dispatched = 0, finished = 0;
};

/// Where rays come from and go to: the ray generator and the shader.
class RayFeed {
 public:
  virtual ~RayFeed() = default;
  /// The next ray to dispatch, if there is one now.
  virtual bool pull(MachineRay& out) = 0;
  /// A finished ray, taken by the shader in cycle `now`; may make new rays available (then
  /// the machine's dispatcher is woken for the next cycle).
  virtual void finished(const MachineResult& result, Cycle now) = 0;
};

class TniMachine final : public Component {
 public:
  /// Adds itself to the system's engine (after the memory system's components) and becomes the
  /// owner of every unit's L1. `tree` and `image` must outlive it. `read_lvb_headers`: closest
  /// rays read their leaf's LVB header (storage list_header with LVB on).
  TniMachine(MemorySystem& memory, const TniConfig& config, const KdTree& tree, const SceneImage& image, RayFeed& feed,
             bool read_lvb_headers);
  ~TniMachine() override;

  /// The feed has rays again (between runs); the dispatcher looks in the next cycle.
  void feed_changed(Cycle now);
  /// Appends every lookup the units make (its cycle, unit and address; a lookup refused by a
  /// full RAB is not one, its retry is) to `out` while set: the units' memory trace, which
  /// `lvbrt sim-mem` can replay. nullptr stops recording.
  void record_accesses(std::vector<TraceEntry>* out) { record_ = out; }
  /// Rays dispatched and not yet taken by the shader.
  std::uint64_t in_flight() const { return in_flight_; }
  /// Nothing in flight and nothing to dispatch at the last look.
  bool idle() const { return in_flight_ == 0; }

  void tick(Cycle now) override;
  Cycle next_active() const override { return next_; }
  bool busy() const override { return in_flight_ != 0; }
  void dump(std::ostream& os) const override;
  void on_input(std::uint32_t unit, Cycle fill) override;  // an L1 fill (L1Cache::set_owner)

  /// Per unit type (0 trv, 1 list, 2 ist): cycles in which a unit issued (an access or a
  /// replayed answer), passes completed, cycles spent stalled on a full RAB.
  struct TypeCounters {
    std::uint64_t *issue_cycles, *passes, *stall_cycles, *stalls;
  };

 private:
  struct RayState;   // a ray's state in the pool
  struct Unit;       // one unit's queues and pipeline
  enum Type : std::uint8_t { kTrv = 0, kList = 1, kIst = 2 };
  // Where a unit's input came from (Unit::input): its own pipeline, another unit, the dispatcher.
  enum Input : std::uint8_t { kLoop = 0, kHandedOver = 1, kFresh = 2 };
  static constexpr std::size_t kNoUnit = ~std::size_t{0};

  void visit_dispatcher(Cycle now);
  void visit_unit(std::size_t u, Cycle now);
  void visit_shader(Cycle now);
  void reschedule_unit(std::size_t u, Cycle now);
  void lower_due(std::size_t slot, Cycle c);  // work for a slot at c (kept if it has earlier work)

  // A unit's op for ray r: start (first line), one line access, the pipeline's end.
  void start_op(std::size_t u, std::uint32_t r);
  bool access_line(std::size_t u, std::uint32_t r, Cycle now);  // false: stalled
  void line_arrived(std::size_t u, std::uint32_t r, Cycle c);
  void complete(std::size_t u, std::uint32_t r, Cycle now);
  void complete_trv(std::size_t u, std::uint32_t r, Cycle now);
  void complete_list(std::size_t u, std::uint32_t r, Cycle now);
  void complete_ist(std::size_t u, std::uint32_t r, Cycle now);

  // Routing.
  void walk_on(std::uint32_t r, int pops_done, Cycle at, Input source);  // after a descent or pops: next node, restarts, or done
  void after_leaf(std::uint32_t r, Cycle at, Input source);
  void enter_leaf(std::uint32_t r, std::uint32_t node, Cycle at, Input source);
  void to_unit(std::size_t u, std::uint32_t r, Cycle ready, Input source);
  void finish(std::uint32_t r, Cycle ready);

  MemorySystem& memory_;
  TniConfig config_;
  const KdTree& tree_;
  const SceneImage& image_;
  RayFeed& feed_;
  bool read_lvb_headers_;
  std::size_t trvs_, lists_, ists_, units_;
  std::vector<Unit> unit_;
  std::unique_ptr<RayState[]> pool_;
  std::vector<std::uint32_t> free_rays_;
  std::vector<std::uint32_t> slots_used_;  // per TRV
  std::uint32_t next_trv_ = 0;             // the dispatcher's round-robin start
  bool dispatcher_waits_ = false;          // no free slot or no ray at the last look
  struct Finished {
    Cycle ready;
    std::uint64_t order;
    std::uint32_t ray;
  };
  std::vector<Finished> output_;  // a heap on (ready, order): the output FIFO
  std::uint64_t output_order_ = 0;
  std::uint64_t in_flight_ = 0;
  DueCalendar due_;
  Cycle next_ = kNever;
  std::size_t shader_slot_ = 0;
  std::size_t visiting_ = kNoUnit;
  std::vector<TraceEntry>* record_ = nullptr;  // the unit whose visit is running (rescheduled after it)
  TypeCounters counters_[3];
  std::uint64_t &rays_dispatched_, &rays_missed_box_, &rays_finished_;
};

}  // namespace lvbrt::sim
