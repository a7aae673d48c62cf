// `lvbrt classes`: the per-light class shares in JSON, and bad options refused.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace lvbrt {
namespace {

using testing::run_lvbrt;

TEST(ClassesCli, JsonSharesPerLight) {
  const auto r = run_lvbrt("classes builtin:cornell --depth 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["per_light"].size(), j["lights"].get<std::size_t>());
  ASSERT_GE(j["lights"].get<int>(), 1);
  EXPECT_EQ(j["max_depth"], 1);
  double lit = 0;
  for (const auto& l : j["per_light"]) {
    const double sum = l["area_lit"].get<double>() + l["area_shadowed"].get<double>() + l["area_test"].get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-9);
    lit += l["area_lit"].get<double>();
  }
  EXPECT_GT(lit, 0) << "the cornell box has lit parts";
  EXPECT_GT(j["memory_bytes"].get<double>(), 0);
}

TEST(ClassesCli, RejectsBadOptions) {
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --depth 13").status, 2);
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --depth -1").status, 2);
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --max-memory 0").status, 2);
  EXPECT_EQ(run_lvbrt("classes /nonexistent.aff").status, 2);
}

}  // namespace
}  // namespace lvbrt
