#include "lvbrt/sim/units/tni_config.h"

#include "lvbrt/base/file_bytes.h"
#include "lvbrt/sim/memsys/toml_reader.h"

namespace lvbrt::sim {
namespace {

// Names accepted in the file for an enumeration, in its order.
template <class E, std::size_t N>
void enumeration(TomlReader& r, const std::string& key, E& out, const char* const (&names)[N]) {
  std::string text = names[static_cast<std::size_t>(out)];
  r.string(key, text);
  for (std::size_t i = 0; i < N; ++i)
    if (text == names[i]) {
      out = static_cast<E>(i);
      return;
    }
  std::string choices;
  for (std::size_t i = 0; i < N; ++i) choices += std::string(i ? ", " : "") + "\"" + names[i] + "\"";
  r.fail(r.node(key), key, "expected one of " + choices + ", got \"" + text + "\"");
}

constexpr const char* kSchedules[] = {"two_pass", "interleaved"};
constexpr const char* kRestarts[] = {"pushdown", "root", "full_stack"};
constexpr const char* kStorages[] = {"leaf_node", "list_header"};

void read_unit_keys(std::size_t type, TomlReader& r, TniConfig& c) {
  switch (type) {
    case 0:
      r.uint("latency", c.trv.latency, 1, 10000);
      r.uint("short_stack", c.trv.short_stack, 1, 64);
      enumeration(r, "restart", c.trv.restart, kRestarts);
      r.uint("ray_slots", c.trv.ray_slots, 1, 1u << 16);
      break;
    case 1:
      r.uint("latency", c.list.latency, 1, 10000);
      if (const toml::node* n = r.node("leaf_mode")) {
        std::string mode = "sequential";
        r.string("leaf_mode", mode);
        if (mode != "sequential") r.fail(n, "leaf_mode", "only \"sequential\" is modelled, got \"" + mode + "\"");
      }
      break;
    default:
      r.uint("latency", c.ist.latency, 1, 10000);
      if (const toml::node* n = r.node("triangle_bytes")) {
        r.uint("triangle_bytes", c.ist.triangle_bytes, 48, 64);
        if (c.ist.triangle_bytes != 48 && c.ist.triangle_bytes != 64)
          r.fail(n, "triangle_bytes", "must be 48 or 64, got " + std::to_string(c.ist.triangle_bytes));
      }
      break;
  }
}

}  // namespace

TniConfig parse_tni_config(std::string_view text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  TniConfig c;
  TomlReader r(root, "", source);
  read_memory_config(root, r, c.memory, [&](std::size_t type, TomlReader& t) { read_unit_keys(type, t, c); });
  if (auto f = r.table("frame")) {
    f->uint("width", c.frame.width, 1, 1u << 15);
    f->uint("height", c.frame.height, 1, 1u << 15);
    f->uint("max_depth", c.frame.max_depth, 0, 64);
    enumeration(*f, "schedule", c.frame.schedule, kSchedules);
    f->boolean("skip_backfacing_lights", c.frame.skip_backfacing_lights);
    f->finish();
  }
  if (auto d = r.table("dispatcher")) {
    d->uint("in_fifo", c.dispatcher.in_fifo, 1, 1u << 20);
    d->uint("out_fifo", c.dispatcher.out_fifo, 1, 1u << 20);
    d->uint("rays_per_cycle", c.dispatcher.rays_per_cycle, 1, 1);
    d->uint("latency", c.dispatcher.latency, 1, 10000);
    d->finish();
  }
  if (auto l = r.table("lvb")) {
    enumeration(*l, "storage", c.lvb.storage, kStorages);
    l->finish();
  }
  if (auto s = r.table("shader")) {
    s->uint("latency", c.shader.latency, 0, 10000);
    s->uint("results_per_cycle", c.shader.results_per_cycle, 1, 1024);
    s->finish();
  }
  r.finish();
  check_memory_config(c.memory, source);
  const auto need = [&](std::size_t type, const char* what) {
    if (c.memory.units[type].count != 0) return;
    const std::string key = c.memory.units[type].name + ".count";
    const toml::node* where = root.at_path(key).node();
    throw InputError(FileLoc{source, where ? static_cast<int>(where->source().begin.line) : 0},
                     key + ": at least one " + what + " is needed");
  };
  need(0, "traversal unit");
  need(1, "list unit");
  need(2, "intersection unit");
  return c;
}

TniConfig load_tni_config(const std::filesystem::path& path) {
  return parse_tni_config(read_file_bytes(path), path.string());
}

nlohmann::json to_json(const TniConfig& c) {
  nlohmann::json j = to_json(c.memory);
  j["trv"]["latency"] = c.trv.latency;
  j["trv"]["short_stack"] = c.trv.short_stack;
  j["trv"]["restart"] = to_string(c.trv.restart);
  j["trv"]["ray_slots"] = c.trv.ray_slots;
  j["list"]["latency"] = c.list.latency;
  j["list"]["leaf_mode"] = "sequential";
  j["ist"]["latency"] = c.ist.latency;
  j["ist"]["triangle_bytes"] = c.ist.triangle_bytes;
  j["frame"] = {{"width", c.frame.width},
                {"height", c.frame.height},
                {"max_depth", c.frame.max_depth},
                {"schedule", to_string(c.frame.schedule)},
                {"skip_backfacing_lights", c.frame.skip_backfacing_lights}};
  j["dispatcher"] = {{"in_fifo", c.dispatcher.in_fifo},
                     {"out_fifo", c.dispatcher.out_fifo},
                     {"rays_per_cycle", c.dispatcher.rays_per_cycle},
                     {"latency", c.dispatcher.latency}};
  j["lvb"] = {{"storage", to_string(c.lvb.storage)}};
  j["shader"] = {{"latency", c.shader.latency}, {"results_per_cycle", c.shader.results_per_cycle}};
  return j;
}

const char* to_string(Schedule s) { return kSchedules[static_cast<std::size_t>(s)]; }
const char* to_string(StackRestart r) { return kRestarts[static_cast<std::size_t>(r)]; }
const char* to_string(LvbStorage s) { return kStorages[static_cast<std::size_t>(s)]; }

}  // namespace lvbrt::sim
