// MshrFile's line index (chained hash buckets) against a plain map,
// under random allocate / release / find with lines that share buckets.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "lvbrt/sim/cache/mshr_file.h"

namespace lvbrt::sim {
namespace {

TEST(MshrFile, IndexAgreesWithAMapUnderRandomUse) {
  for (const std::uint32_t entries : {1u, 2u, 3u, 16u, 64u}) {
    SCOPED_TRACE(entries);
    MshrFile file(entries, 2);
    std::map<std::uint64_t, int> model;  // line -> entry
    std::mt19937_64 rng(entries);
    for (int step = 0; step < 20000; ++step) {
      // Few distinct lines, so finds hit often and buckets are shared.
      const std::uint64_t line = rng() % (3 * entries + 5);
      const auto it = model.find(line);
      ASSERT_EQ(file.find(line), it == model.end() ? -1 : it->second);
      if (it != model.end() && rng() % 2) {
        file.release(it->second);
        model.erase(it);
      } else if (it == model.end()) {
        const int e = file.allocate(line, 0);
        ASSERT_EQ(e < 0, model.size() == entries);
        if (e >= 0) model[line] = e;
      }
      ASSERT_EQ(file.in_use(), model.size());
    }
    for (const auto& [line, e] : model) EXPECT_EQ(file.find(line), e);
  }
}

// An entry starts with its allocating waiter; waiters come back oldest first (waiters() leaves
// them parked, the next allocation resets them); the newest one can be changed in place; an
// entry parks at most waiters_per_entry, counting the ones taken, until it is released.
TEST(MshrFile, WaitersAreParkedInOrderUpToTheEntryBound) {
  MshrFile file(2, 4);
  const int e = file.allocate(7, 100);
  ASSERT_GE(e, 0);
  EXPECT_EQ(file.find(7), e);
  ASSERT_TRUE(file.add_waiter(e, 40));
  file.newest_waiter(e) = 41;
  ASSERT_TRUE(file.add_waiter(e, 42));
  EXPECT_EQ(file.waiting(e), 3u);
  EXPECT_EQ(file.pop_waiter(e), 100u);
  const auto parked = file.waiters(e);
  EXPECT_EQ(std::vector<std::uint32_t>(parked.begin(), parked.end()), (std::vector<std::uint32_t>{41, 42}));
  EXPECT_EQ(file.waiting(e), 2u) << "waiters() leaves them parked";
  const auto rest = file.take_waiters(e);
  EXPECT_EQ(std::vector<std::uint32_t>(rest.begin(), rest.end()), (std::vector<std::uint32_t>{41, 42}));
  EXPECT_EQ(file.waiting(e), 0u);
  EXPECT_TRUE(file.add_waiter(e, 43));
  EXPECT_FALSE(file.add_waiter(e, 44)) << "taken waiters do not free their slots until the entry is released";
  ASSERT_GE(file.allocate(9, 1), 0);
  EXPECT_LT(file.allocate(11, 7), 0) << "no free entry";
  EXPECT_LT(file.find(11), 0);
  file.release(e);
  const int again = file.allocate(8, 0);
  ASSERT_GE(again, 0);
  EXPECT_EQ(file.waiters(again).size(), 1u) << "an allocation resets the waiters a release left parked";
  for (std::uint32_t w = 1; w < 4; ++w) EXPECT_TRUE(file.add_waiter(again, w));
  EXPECT_FALSE(file.add_waiter(again, 4));
  EXPECT_EQ(file.pop_waiter(again), 0u);
}

}  // namespace
}  // namespace lvbrt::sim
