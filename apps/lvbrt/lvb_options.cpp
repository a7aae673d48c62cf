#include "lvb_options.h"

namespace lvbrt::cli {

void add_lvb_test_option(CLI::App& cmd, std::string& value) {
  cmd.add_option("--lvb-test", value,
                 "Which leaf boxes block a shaft when the bits are computed: conservative (may intersect it: the only "
                 "test safe for rendering), or a STUDY MODE, NOT SAFE FOR RENDERING (it culls shadow rays that are "
                 "blocked): naive (a box corner inside a frustum or a frustum vertex inside the box), all-corners (the "
                 "box wholly inside a frustum), centre (the box's centre inside a frustum)")
      ->check(CLI::IsMember({"conservative", "naive", "all-corners", "centre"}))
      ->capture_default_str();
}

void add_lvb_test_json(nlohmann::json& j, BlockerTest test) {
  j["lvb_test"] = to_string(test);
  j["safe_for_rendering"] = safe_for_rendering(test);
}

std::string lvb_test_note(BlockerTest test) {
  if (safe_for_rendering(test)) return "";
  return std::string(", ") + to_string(test) + " test (a study mode: NOT safe for rendering)";
}

}  // namespace lvbrt::cli
