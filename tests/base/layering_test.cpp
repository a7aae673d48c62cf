// Enforces the one-way module dependencies of docs/ARCHITECTURE.md by scanning #include lines:
// a module may include only itself and the modules below it.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

namespace {

namespace fs = std::filesystem;

// module -> modules it may include (besides itself). Keep in sync with src/lvbrt/CMakeLists.txt.
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"base", {}},
    {"geometry", {"base"}},
    {"scene", {"base", "geometry"}},
    {"io", {"base", "geometry", "scene"}},
    {"accel", {"base", "geometry"}},
    {"lvb", {"base", "geometry", "scene", "accel"}},
    {"visibility", {"base", "geometry", "accel"}},
    {"render", {"base", "geometry", "scene", "accel", "lvb", "visibility"}},
    // The simulator's folders: core <- dram, cache <- memsys <- units; only units sees the
    // ray tracer (it runs the software traversal's code and the LVB bits).
    {"sim/core", {"base"}},
    {"sim/dram", {"base", "sim/core"}},
    {"sim/cache", {"base", "sim/core"}},
    {"sim/memsys", {"base", "sim/core", "sim/dram", "sim/cache"}},
    {"sim/units", {"base", "geometry", "scene", "accel", "lvb", "sim/core", "sim/dram", "sim/cache", "sim/memsys"}},
};

// A file's module: its folder under src/lvbrt, or for the simulator sim/<folder>.
std::string module_of(const fs::path& rel) {
  auto it = rel.begin();
  std::string m = it->string();
  if (m == "sim" && std::next(it) != rel.end() && std::next(it)->has_extension() == false) m += "/" + std::next(it)->string();
  return m;
}

TEST(Layering, ModulesIncludeOnlyTheModulesBelowThem) {
  const fs::path src = fs::path(LVBRT_SOURCE_DIR) / "src" / "lvbrt";
  const std::regex include_re(R"(#include\s+"lvbrt/([a-z_]+)/([a-z_]+/)?)");
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(src)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), src);
    const std::string ext = rel.extension().string();
    if (ext != ".h" && ext != ".cpp" && ext != ".in") continue;
    const std::string module = module_of(rel);
    const auto allowed = kAllowed.find(module);
    ASSERT_NE(allowed, kAllowed.end()) << "module '" << module << "' missing from the layering table";
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      std::string target = m[1];
      if (target == "sim" && m[2].matched) target += "/" + m[2].str().substr(0, m[2].length() - 1);
      EXPECT_TRUE(target == module || allowed->second.count(target))
          << rel.string() << ":" << number << " includes module '" << target << "'";
    }
    ++files;
  }
  EXPECT_GT(files, 20u);
}

}  // namespace
