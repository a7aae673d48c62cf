#include "lvbrt/sim/units/tni_machine.h"

#include <algorithm>
#include <bit>
#include <deque>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

#include "lvbrt/sim/core/engine.h"

namespace lvbrt::sim {

// A ray from dispatch to the shader: the software traversal's state (walk, closest-hit state),
// the leaf it is testing, the hardware's short-stack bookkeeping and the op in progress.
// Laid out by use: what every pass reads first (its unit bookkeeping and op), the ray and its
// hit state next, the walk (whose stack is used from its start) last: with about a thousand
// rays in flight their states do not stay in the host's caches, so a pass should touch few
// host cache lines.
struct TniMachine::RayState {
  std::uint32_t home = 0;  // its traversal unit, which holds its slot
  // The op in progress at a unit: its line addresses and how many have arrived.
  std::uint8_t lines = 0, lines_done = 0;
  bool blocked = false;
  bool header_pending = false;  // an LVB header to read before the leaf's first index
  std::uint64_t line[2] = {0, 0};
  // The leaf it is testing: id, list start, triangle count, next triangle.
  std::uint32_t leaf_id = 0, first = 0, count = 0, k = 0;
  // The short stack (tni-simulator.md §2.1): entries the hardware holds of the walk's, the
  // push-down node's depth, and the re-descent passes still to make after a restart.
  std::uint32_t hw = 0, pushdown_depth = 0, restart_left = 0;
  MachineRay in;
  WatertightRay wray{lvbrt::Ray{}};
  kd_detail::ClosestHitState closest;
  MachineResult result;
  kd_detail::KdWalk walk;
};

namespace {

// A queue of (cycle, ray) in cycle order on a ring that grows when full (a unit's queues hold
// at most the rays of the machine, so it stops growing early). Entries of one cycle keep a
// priority order, then arrival order.
class RayFifo {
 public:
  struct Entry {
    Cycle cycle;
    std::uint32_t priority;
    std::uint32_t ray;
  };
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  const Entry& front() const { return buf_[head_]; }
  void push_back(Cycle c, std::uint32_t r) { insert({c, 0, r}); }
  void push_front(Cycle c, std::uint32_t r) {
    if (size_ == buf_.size()) grow();
    head_ = (head_ + buf_.size() - 1) & (buf_.size() - 1);
    buf_[head_] = {c, 0, r};
    ++size_;
  }
  /// Inserts behind every entry of an earlier cycle, or of the same cycle and a priority not
  /// after this one's: entries arrive nearly in order, so this is usually a push at the back.
  void insert(const Entry& e) {
    if (size_ == buf_.size()) grow();
    const std::size_t mask = buf_.size() - 1;
    std::size_t at = size_;
    while (at > 0) {
      const Entry& before = buf_[(head_ + at - 1) & mask];
      if (before.cycle < e.cycle || (before.cycle == e.cycle && before.priority <= e.priority)) break;
      buf_[(head_ + at) & mask] = before;
      --at;
    }
    buf_[(head_ + at) & mask] = e;
    ++size_;
  }
  void pop_front() {
    head_ = (head_ + 1) & (buf_.size() - 1);
    --size_;
  }

 private:
  void grow() {
    std::vector<Entry> bigger(std::max<std::size_t>(16, 2 * buf_.size()));
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = buf_[(head_ + i) & (buf_.size() - 1)];
    buf_ = std::move(bigger);
    head_ = 0;
  }
  std::vector<Entry> buf_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace

// One unit: its input, started ops waiting for their next line, and its L1's queues. The
// pipeline itself needs no queue: an op's functional step runs when the op enters it (its
// line has arrived: nothing it reads can change before its exit), and its result is handed on
// with the exit cycle, so a unit is visited only to issue.
struct TniMachine::Unit {
  Type type = kTrv;
  std::uint32_t latency = 1;
  L1Cache* l1 = nullptr;
  TimedQueue<ParkedRun>* responses = nullptr;
  TimedQueue<std::uint8_t>* retries = nullptr;
  unsigned line_shift = 6;
  Cycle hit_latency = 0;
  // Rays handed to the unit, by ready cycle. A cycle's ready inputs are taken in the order of
  // their source [open]: the unit's own pipeline looping a ray back, other units, fresh rays
  // from the dispatcher (the paper does not say how a unit arbitrates; this keeps rays in
  // flight from waiting behind new ones).
  RayFifo input;
  RayFifo pending;   // started ops whose next line access is due (before new input), by earliest cycle
  bool blocked = false;           // a lookup stalled: waits for the L1's retry notice
  Cycle stalled_at = 0;
  Cycle busy_until = 0;           // replaying answers until this cycle
};

TniMachine::TniMachine(MemorySystem& memory, const TniConfig& config, const KdTree& tree, const SceneImage& image,
                       RayFeed& feed, bool read_lvb_headers)
    : Component("units", memory.core_clock()),
      memory_(memory),
      config_(config),
      tree_(tree),
      image_(image),
      feed_(feed),
      read_lvb_headers_(read_lvb_headers),
      trvs_(config.memory.units[kTrv].count),
      lists_(config.memory.units[kList].count),
      ists_(config.memory.units[kIst].count),
      units_(memory.units()),
      unit_(memory.units()),
      slots_used_(config.memory.units[kTrv].count, 0),
      rays_dispatched_(memory.stats().counter("rays.dispatched", "rays the dispatcher took from the feed")),
      rays_missed_box_(memory.stats().counter("rays.missed_box", "rays that missed the scene box (no traversal)")),
      rays_finished_(memory.stats().counter("rays.finished", "rays the shader took")) {
  if (trvs_ == 0 || lists_ == 0 || ists_ == 0) throw std::invalid_argument("units: every unit type needs at least one unit");
  const char* names[3] = {"trv", "list", "ist"};
  for (int t = 0; t < 3; ++t) {
    const std::string p = std::string("units.") + names[t] + ".";
    counters_[t] = {&memory.stats().counter(p + "issue_cycles", "cycles in which a unit issued a lookup or took a replayed answer"),
                    &memory.stats().counter(p + "passes", "passes (ops through the pipeline)"),
                    &memory.stats().counter(p + "stall_cycles", "cycles units waited after a full RAB refused a lookup"),
                    &memory.stats().counter(p + "stalls", "lookups a full RAB refused")};
  }
  const std::uint32_t latencies[3] = {config.trv.latency, config.list.latency, config.ist.latency};
  for (std::size_t u = 0; u < units_; ++u) {
    Unit& un = unit_[u];
    un.type = static_cast<Type>(memory.unit_type(u));
    un.latency = latencies[un.type];
    un.l1 = &memory.l1(u);
    un.l1->set_owner(*this, static_cast<std::uint32_t>(u));
    un.responses = &un.l1->responses();
    un.retries = &un.l1->retries();
    un.line_shift = static_cast<unsigned>(std::countr_zero(un.l1->config().geometry.line_bytes));
    un.hit_latency = un.l1->config().geometry.hit_latency;
  }
  const std::size_t rays = std::size_t{trvs_} * config.trv.ray_slots;
  if (rays >= (std::size_t{1} << 31)) throw std::invalid_argument("units: more ray slots than 32-bit ray ids");
  pool_ = std::make_unique<RayState[]>(rays);
  free_rays_.reserve(rays);
  for (std::size_t r = rays; r-- > 0;) free_rays_.push_back(static_cast<std::uint32_t>(r));
  shader_slot_ = units_ + 1;
  due_.reset(units_ + 2, 0);
  lower_due(0, 0);
  memory.engine().add(*this);
}

TniMachine::~TniMachine() = default;

void TniMachine::lower_due(std::size_t slot, Cycle c) {
  if (c >= due_.key(slot)) return;
  due_.set(slot, c);
  if (c < next_) next_ = c;
  wake(c);
}

void TniMachine::feed_changed(Cycle now) { lower_due(0, now + 1); }

void TniMachine::on_input(std::uint32_t unit, Cycle fill) { lower_due(unit + 1, fill + 1); }

// --- The dispatcher ---------------------------------------------------------------------

void TniMachine::visit_dispatcher(Cycle now) {
  Cycle next = kNever;
  // A traversal unit with a free slot, round-robin from the one after the last assigned.
  std::size_t t = trvs_;
  for (std::size_t i = 0; i < trvs_; ++i) {
    const std::size_t c = (next_trv_ + i) % trvs_;
    if (slots_used_[c] < config_.trv.ray_slots) {
      t = c;
      break;
    }
  }
  MachineRay mr;
  if (t != trvs_ && feed_.pull(mr)) {
    next_trv_ = static_cast<std::uint32_t>((t + 1) % trvs_);
    const std::uint32_t r = free_rays_.back();
    free_rays_.pop_back();
    RayState& s = pool_[r];
    s = RayState{};
    s.in = mr;
    s.wray = WatertightRay(mr.ray);
    s.home = static_cast<std::uint32_t>(t);
    s.result.tag = mr.tag;
    s.result.kind = mr.kind;
    s.result.dispatched = now;
    if (mr.kind == RayKind::kClosest) s.closest = kd_detail::ClosestHitState(mr.ray);
    ++slots_used_[t];
    ++in_flight_;
    ++rays_dispatched_;
    const Cycle at = now + config_.dispatcher.latency;
    if (mr.kind == RayKind::kLeafOnly) {
      enter_leaf(r, tree_.leaves()[mr.leaf].node, at, kFresh);
    } else if (!s.walk.start(tree_, mr.ray)) {
      ++rays_missed_box_;
      finish(r, at);
    } else {
      walk_on(r, 0, at, kFresh);
    }
    next = now + 1;  // one ray per cycle
  }
  due_.set_due(0, next);
}

// --- Routing between units ---------------------------------------------------------------

// The ray's op at unit u is known now: its addresses are set here, and the host is asked for
// what the op will read (the unit's tag set, the node or triangle), which with about a
// thousand rays in flight is rarely in its caches.
void TniMachine::to_unit(std::size_t u, std::uint32_t r, Cycle ready, Input source) {
  Unit& un = unit_[u];
  start_op(u, r);
  un.l1->prefetch(pool_[r].line[0] << un.line_shift);
  un.input.insert({ready, source, r});
  // The unit being visited is rescheduled after its visit anyway.
  if (u != visiting_) lower_due(u + 1, ready);
}

void TniMachine::finish(std::uint32_t r, Cycle ready) {
  output_.push_back({ready + config_.shader.latency, output_order_++, r});
  std::push_heap(output_.begin(), output_.end(), [](const Finished& a, const Finished& b) {
    return a.ready != b.ready ? a.ready > b.ready : a.order > b.order;
  });
  lower_due(shader_slot_, ready + config_.shader.latency);
}

// After a descent or pops of the walk (pops_done of them already made by walk.pop()): drops
// the entries beyond the closest hit, then sends the ray to its traversal unit for the next
// node, after the re-descent passes of a restart when the entry reached was one the short
// stack had dropped; or to the shader when nothing is left.
void TniMachine::walk_on(std::uint32_t r, int pops_done, Cycle at, Input source) {
  RayState& s = pool_[r];
  const float far = s.in.kind == RayKind::kClosest ? s.closest.frontier() : s.in.ray.tmax;
  const int before = s.walk.depth() + pops_done;
  if (!s.walk.next(far)) {
    finish(r, at);
    return;
  }
  const auto pops = static_cast<std::uint32_t>(before - s.walk.depth());
  if (pops > 0 && config_.trv.restart != StackRestart::kFullStack) {
    if (pops <= s.hw) {
      s.hw -= pops;
    } else {
      const std::uint32_t from = config_.trv.restart == StackRestart::kRoot ? 0 : s.pushdown_depth;
      s.restart_left = image_.depth(s.walk.node()) - from;
      s.hw = std::min<std::uint32_t>(config_.trv.short_stack, static_cast<std::uint32_t>(s.walk.depth()));
      ++s.result.restarts;
    }
  }
  to_unit(s.home, r, at, source);
}

void TniMachine::after_leaf(std::uint32_t r, Cycle at, Input source) {
  RayState& s = pool_[r];
  if (s.in.kind == RayKind::kLeafOnly || (s.in.kind == RayKind::kAny && s.blocked) || !s.walk.pop()) {
    finish(r, at);
    return;
  }
  walk_on(r, 1, at, source);
}

void TniMachine::enter_leaf(std::uint32_t r, std::uint32_t node, Cycle at, Input source) {
  RayState& s = pool_[r];
  const KdNode& n = tree_.nodes()[node];
  s.leaf_id = tree_.leaf_id(node);
  s.first = n.first_triangle();
  s.count = n.triangle_count();
  s.k = 0;
  s.header_pending = read_lvb_headers_ && s.in.kind == RayKind::kClosest;
  if (s.count == 0) {  // only a leaf-only ray can name an empty leaf
    after_leaf(r, at, source);
    return;
  }
  to_unit(trvs_ + s.home % lists_, r, at, source);
}

// --- A unit's ops --------------------------------------------------------------------------

void TniMachine::start_op(std::size_t u, std::uint32_t r) {
  RayState& s = pool_[r];
  const Unit& un = unit_[u];
  s.lines_done = 0;
  s.lines = 1;
  switch (un.type) {
    case kTrv: {
      // A restart's re-descent fetches the ancestors of the walk's node, top down.
      std::uint32_t node = s.walk.node();
      // The pass's functional step reads the node when its line arrives: have the host fetch
      // it meanwhile (the rays in flight are spread over the whole tree).
      __builtin_prefetch(&tree_.nodes()[node]);
      for (std::uint32_t i = 0; i < s.restart_left; ++i) node = image_.parent(node);
      s.line[0] = image_.node_address(node) >> un.line_shift;
      break;
    }
    case kList:
      s.line[0] = (s.header_pending ? image_.lvb_header_address(s.leaf_id) : image_.list_address(s.first + s.k)) >>
                  un.line_shift;
      break;
    case kIst: {
      const std::uint32_t tri = tree_.triangle_indices()[s.first + s.k];
      __builtin_prefetch(&tree_.triangles()[tri]);
      const std::uint64_t a = image_.triangle_address(tri);
      s.line[0] = a >> un.line_shift;
      s.line[1] = (a + image_.triangle_bytes() - 1) >> un.line_shift;
      s.lines = s.line[1] != s.line[0] ? 2 : 1;
      break;
    }
  }
}

bool TniMachine::access_line(std::size_t u, std::uint32_t r, Cycle now) {
  Unit& un = unit_[u];
  RayState& s = pool_[r];
  const AccessResult res = un.l1->access(s.line[s.lines_done] << un.line_shift, r, now);
  if (res == AccessResult::kStall) {
    un.blocked = true;
    un.stalled_at = now;
    ++*counters_[un.type].stalls;
    return false;
  }
  ++*counters_[un.type].issue_cycles;
  if (record_) record_->push_back({now, static_cast<std::uint32_t>(u), s.line[s.lines_done] << un.line_shift});
  if (res == AccessResult::kHit) line_arrived(u, r, now);
  return true;  // a miss parks the ray in the RAB row of its line
}

// Ray r's line is there in cycle c (a hit, or its RAB row's replay): the next line, or the
// pipeline, out of which the op comes `latency` cycles later with its result.
void TniMachine::line_arrived(std::size_t u, std::uint32_t r, Cycle c) {
  Unit& un = unit_[u];
  RayState& s = pool_[r];
  if (++s.lines_done < s.lines) {
    un.pending.push_back(c + 1, r);
    return;
  }
  complete(u, r, c + un.hit_latency + un.latency);
}

void TniMachine::complete(std::size_t u, std::uint32_t r, Cycle now) {
  ++*counters_[unit_[u].type].passes;
  note_progress();
  switch (unit_[u].type) {
    case kTrv: complete_trv(u, r, now); break;
    case kList: complete_list(u, r, now); break;
    case kIst: complete_ist(u, r, now); break;
  }
}

void TniMachine::complete_trv(std::size_t u, std::uint32_t r, Cycle now) {
  RayState& s = pool_[r];
  ++s.result.trv_passes;
  if (s.restart_left > 0) {  // a re-descent pass: the next one, or the node itself
    --s.restart_left;
    to_unit(u, r, now + 1, kLoop);
    return;
  }
  const int before = s.walk.depth();
  switch (s.walk.step(tree_.nodes()[s.walk.node()])) {
    case kd_detail::KdWalk::Step::kInner:
      if (s.walk.depth() > before) s.hw = std::min(s.hw + 1, config_.trv.short_stack);
      // No entry left: everything the ray still visits is below this node (Horn et al.'s push-down).
      if (s.walk.depth() == 0) s.pushdown_depth = image_.depth(s.walk.node());
      walk_on(r, 0, now + 1, kLoop);
      break;
    case kd_detail::KdWalk::Step::kLeaf:
      enter_leaf(r, s.walk.node(), now + config_.memory.hop_latency, kHandedOver);
      break;
    case kd_detail::KdWalk::Step::kEmptyLeaf:
      after_leaf(r, now + 1, kLoop);
      break;
  }
}

void TniMachine::complete_list(std::size_t u, std::uint32_t r, Cycle now) {
  RayState& s = pool_[r];
  ++s.result.list_passes;
  if (s.header_pending) {  // the LVB header read; the first index next
    s.header_pending = false;
    to_unit(u, r, now + 1, kLoop);
    return;
  }
  to_unit(trvs_ + lists_ + (u - trvs_) % ists_, r, now + config_.memory.hop_latency, kHandedOver);
}

void TniMachine::complete_ist(std::size_t u, std::uint32_t r, Cycle now) {
  (void)u;
  RayState& s = pool_[r];
  ++s.result.ist_passes;
  const std::uint32_t tri = tree_.triangle_indices()[s.first + s.k];
  if (s.in.kind == RayKind::kClosest)
    kd_detail::closest_hit_triangle(tree_, s.in.ray, s.wray, tri, s.leaf_id, tree_.leaves()[s.leaf_id].cell, s.closest);
  else if (kd_detail::any_hit_triangle(tree_, s.in.ray, s.wray, tri))
    s.blocked = true;
  ++s.k;
  const Cycle at = now + config_.memory.hop_latency;
  if (s.blocked || s.k == s.count)
    after_leaf(r, at, kHandedOver);  // back to its traversal unit, or done
  else
    to_unit(trvs_ + s.home % lists_, r, at, kHandedOver);  // the next index
}

// --- Visits ------------------------------------------------------------------------------

void TniMachine::visit_unit(std::size_t u, Cycle now) {
  Unit& un = unit_[u];
  L1Cache& l1 = *un.l1;
  // The unit's L1 first: its ticks in a cycle come before its owner's work (L1Cache::catch_up).
  if (skip_idle())
    l1.catch_up(now);
  else
    l1.tick(now);
  while (un.retries->ready(now)) {
    un.retries->pop();
    if (un.blocked) {
      *counters_[un.type].stall_cycles += now - un.stalled_at;
      un.blocked = false;
    }
  }
  // One issue per cycle: a replayed answer first, then a started op's next line, then new input.
  if (now >= un.busy_until) {
    if (un.responses->ready(now)) {
      un.busy_until = un.responses->take_run(now, [&](const ParkedRun& run, Cycle c) {
        for (std::uint32_t i = 0; i < run.count; ++i) line_arrived(u, run.token + i, c + i);
        *counters_[un.type].issue_cycles += run.count;
        return Cycle{run.count};
      });
    } else if (!un.blocked) {
      if (!un.pending.empty() && un.pending.front().cycle <= now) {
        const std::uint32_t r = un.pending.front().ray;
        un.pending.pop_front();
        if (!access_line(u, r, now)) un.pending.push_front(now + 1, r);
      } else if (!un.input.empty() && un.input.front().cycle <= now) {
        const std::uint32_t r = un.input.front().ray;
        un.input.pop_front();
        if (!access_line(u, r, now)) un.pending.push_front(now + 1, r);
      }
    }
  }
  reschedule_unit(u, now);
}

void TniMachine::reschedule_unit(std::size_t u, Cycle now) {
  Unit& un = unit_[u];
  const Cycle due = un.l1->owner_visit();
  const Cycle earliest_issue = std::max(now + 1, un.busy_until);
  Cycle issue = kNever;
  if (!un.responses->empty()) issue = std::max(earliest_issue, un.responses->next_ready());
  if (un.blocked) {
    if (!un.retries->empty()) issue = std::min(issue, std::max(now + 1, un.retries->next_ready()));
  } else {
    if (!un.pending.empty()) issue = std::min(issue, std::max(earliest_issue, un.pending.front().cycle));
    if (!un.input.empty()) issue = std::min(issue, std::max(earliest_issue, un.input.front().cycle));
  }
  due_.set_due(u + 1, std::min(due, issue));
}

void TniMachine::visit_shader(Cycle now) {
  const auto later = [](const Finished& a, const Finished& b) {
    return a.ready != b.ready ? a.ready > b.ready : a.order > b.order;
  };
  for (std::uint32_t n = 0; n < config_.shader.results_per_cycle && !output_.empty() && output_.front().ready <= now; ++n) {
    std::pop_heap(output_.begin(), output_.end(), later);
    const std::uint32_t r = output_.back().ray;
    output_.pop_back();
    RayState& s = pool_[r];
    MachineResult res = s.result;
    res.finished = now;
    if (s.in.kind == RayKind::kClosest) {
      res.hit = s.closest.best;
      if (!res.hit.hit()) res.hit.t = s.in.ray.tmax;
    } else {
      res.blocked = s.blocked;
    }
    --slots_used_[s.home];
    --in_flight_;
    ++rays_finished_;
    free_rays_.push_back(r);
    note_progress();
    feed_.finished(res, now);
    lower_due(0, now + 1);  // a slot is free, and the feed may have new rays
  }
  due_.set_due(shader_slot_, output_.empty() ? kNever : std::max(now + 1, output_.front().ready));
}

void TniMachine::tick(Cycle now) {
  const auto visit = [&](std::size_t slot) {
    if (slot == 0)
      visit_dispatcher(now);
    else if (slot == shader_slot_)
      visit_shader(now);
    else {
      visiting_ = slot - 1;
      visit_unit(slot - 1, now);
      visiting_ = kNoUnit;
    }
  };
  if (!skip_idle()) {
    // Under --no-skip every slot is visited every cycle, which checks the due bookkeeping.
    for (std::size_t s = 0; s < due_.slots(); ++s) visit(s);
  } else {
    const Cycle earliest = due_.advance();
    if (earliest == now) {
      const std::span<const std::uint64_t> due = due_.due();
      for (std::size_t w = 0; w < due.size(); ++w)
        for (std::uint64_t bits = due[w]; bits != 0; bits &= bits - 1)
          visit(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)));
    } else if (earliest < now) {
      for (std::size_t s = 0; s < due_.slots(); ++s)
        if (due_.key(s) <= now) visit(s);
    }
  }
  next_ = due_.advance();
}

void TniMachine::dump(std::ostream& os) const {
  os << "rays in flight " << in_flight_ << ", output " << output_.size();
  for (std::size_t u = 0; u < units_; ++u) {
    const Unit& un = unit_[u];
    if (un.input.empty() && un.pending.empty() && !un.blocked) continue;
    os << "\n    unit " << u << ": input " << un.input.size() << ", pending " << un.pending.size()
       << (un.blocked ? ", blocked on a full RAB" : "") << ", RAB rows in use " << un.l1->rows_in_use();
  }
}

}  // namespace lvbrt::sim
