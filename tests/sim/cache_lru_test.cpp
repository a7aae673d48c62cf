// Caches against an independent brute-force LRU model (tni-simulator.md §5.2).

#include <gtest/gtest.h>

#include <list>
#include <random>

#include "lvbrt/sim/cache/tag_array.h"
#include "lvbrt/sim/memsys/trace_replay.h"

namespace lvbrt::sim {
namespace {

// Reference: one std::list per set, most recent first. Written without TagArray's stamps.
class ListLru {
 public:
  ListLru(std::uint64_t sets, std::size_t ways) : sets_(sets), ways_(ways), lists_(sets) {}
  bool access(std::uint64_t line) {
    std::list<std::uint64_t>& l = lists_[line % sets_];
    for (auto it = l.begin(); it != l.end(); ++it)
      if (*it == line) {
        l.splice(l.begin(), l, it);
        return true;
      }
    l.push_front(line);
    if (l.size() > ways_) l.pop_back();
    return false;
  }

 private:
  std::uint64_t sets_;
  std::size_t ways_;
  std::vector<std::list<std::uint64_t>> lists_;
};

std::vector<std::uint64_t> random_lines(std::size_t n, std::uint64_t range, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint64_t> out(n);
  for (auto& v : out) v = rng() % range;
  return out;
}
std::vector<std::uint64_t> strided_lines(std::size_t n, std::uint64_t stride, std::uint64_t wrap) {
  std::vector<std::uint64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = (i * stride) % wrap;
  return out;
}
std::vector<std::uint64_t> looping_lines(std::size_t n, std::uint64_t loop) {
  std::vector<std::uint64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = i % loop;
  return out;
}

std::vector<bool> run_tags(TagArray& t, const std::vector<std::uint64_t>& lines) {
  std::vector<bool> hits;
  for (std::uint64_t l : lines) {
    const bool h = t.access(l);
    if (!h) t.install_absent(l);
    hits.push_back(h);
  }
  return hits;
}
std::vector<bool> run_model(ListLru& m, const std::vector<std::uint64_t>& lines) {
  std::vector<bool> hits;
  for (std::uint64_t l : lines) hits.push_back(m.access(l));
  return hits;
}

struct Shape {
  std::uint32_t sets, ways;
};

TEST(CacheLru, TagArrayMatchesListModelOnRandomStridedAndLoopingTraces) {
  const std::vector<std::pair<std::string, std::vector<std::uint64_t>>> traces{
      {"random", random_lines(20000, 700, 1)},       {"random-wide", random_lines(20000, 5000, 2)},
      {"strided", strided_lines(20000, 17, 3000)},   {"strided-pow2", strided_lines(20000, 64, 8192)},
      {"loop-fits", looping_lines(20000, 60)},       {"loop-exceeds", looping_lines(20000, 300)}};
  for (const Shape s : {Shape{64, 2}, Shape{16, 4}, Shape{1, 64}, Shape{128, 1}, Shape{32, 8}}) {
    for (const auto& [name, lines] : traces) {
      SCOPED_TRACE(name + " sets " + std::to_string(s.sets) + " ways " + std::to_string(s.ways));
      TagArray tags(s.sets, s.ways);
      ListLru model(s.sets, s.ways);
      const auto got = run_tags(tags, lines), want = run_model(model, lines);
      ASSERT_EQ(got.size(), want.size());
      EXPECT_EQ(got, want);
    }
  }
}

// LRU is a stack algorithm: with the set count fixed, a cache with more ways holds a
// superset of the lines of one with fewer, so every hit of the smaller one is a hit of the
// larger. Fully associative (one set) is the case the issue names.
TEST(CacheLru, LargerFullyAssociativeCacheNeverMissesMore) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto lines = random_lines(30000, 400 + 100 * seed, seed);
    for (std::uint32_t small : {8u, 32u, 128u}) {
      TagArray a(1, small), b(1, small * 2);
      const auto ha = run_tags(a, lines), hb = run_tags(b, lines);
      std::size_t miss_a = 0, miss_b = 0;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        EXPECT_TRUE(!ha[i] || hb[i]) << "access " << i << " hits in " << small << " ways but not in " << 2 * small;
        miss_a += !ha[i], miss_b += !hb[i];
      }
      EXPECT_LE(miss_b, miss_a);
    }
    // Same for set-associative caches with equal set counts.
    TagArray c(32, 2), d(32, 4);
    const auto hc = run_tags(c, lines), hd = run_tags(d, lines);
    for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_TRUE(!hc[i] || hd[i]);
  }
}

// Why the comparison above keeps the set count: a set-associative cache can beat a fully
// associative LRU of the same size (here a loop of 3 lines over 2 lines of storage).
TEST(CacheLru, FullyAssociativeIsNotAlwaysBetterThanSetAssociativeOfEqualSize) {
  std::vector<std::uint64_t> loop;
  for (int i = 0; i < 30; ++i) loop.push_back(static_cast<std::uint64_t>(i % 3));
  TagArray fa(1, 2), sa(2, 1);
  const auto hf = run_tags(fa, loop), hs = run_tags(sa, loop);
  EXPECT_EQ(std::count(hf.begin(), hf.end(), true), 0);
  EXPECT_GT(std::count(hs.begin(), hs.end(), true), 0);
}

// The timed L1 in blocking mode (one outstanding access) must see exactly the model's
// hit/miss sequence, whatever the L2 and DRAM do underneath.
TEST(CacheLru, TimedL1InBlockingModeMatchesTheModel) {
  MemoryConfig cfg;
  const UnitTypeMemory& trv = cfg.units[0];
  const std::uint32_t line = trv.l1.geometry.line_bytes;
  for (const auto& lines : {random_lines(3000, 600, 9), strided_lines(3000, 33, 2000), looping_lines(3000, 140)}) {
    std::vector<TraceEntry> trace;
    for (std::uint64_t l : lines) trace.push_back({0, 0, l * line + 8});
    MemorySystem system(cfg);
    TraceReplay replay(system, trace, ReplayOptions{1, true});
    system.engine().run([&] { return replay.done(); });
    ListLru model(trv.l1.geometry.sets(), trv.l1.geometry.ways);
    const auto want = run_model(model, lines);
    for (std::size_t i = 0; i < lines.size(); ++i)
      ASSERT_EQ(replay.outcomes()[i] == AccessResult::kHit, want[i]) << "access " << i;
  }
}

}  // namespace
}  // namespace lvbrt::sim
