#pragma once
// Strict reading of a TOML configuration: every key is read by name, finish() rejects the
// rest, and each error names the file, line and dotted key ("cfg.toml:3: dram.schedular:
// unknown key"). The memory system's configuration and the simulator's (sim/units) read
// their tables with it.

#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "lvbrt/base/error.h"

namespace lvbrt::sim {

/// One table of a TOML document. Errors carry the dotted key and the source line when
/// toml++ knows it.
class TomlReader {
 public:
  TomlReader(const toml::table& t, std::string path, const std::string& source) : t_(t), path_(std::move(path)), source_(source) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& what) const {
    const int line = node ? static_cast<int>(node->source().begin.line) : static_cast<int>(t_.source().begin.line);
    throw InputError(FileLoc{source_, line}, dotted(key) + ": " + what);
  }
  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }

  template <class T>
  void uint(const std::string& key, T& out, std::uint64_t lo, std::uint64_t hi) {
    const toml::node* n = take(key);
    if (!n) return;
    const auto* v = n->as_integer();
    if (!v) fail(n, key, "expected an integer, got " + type_name(*n));
    const std::int64_t x = v->get();
    if (x < 0 || static_cast<std::uint64_t>(x) < lo || static_cast<std::uint64_t>(x) > hi)
      fail(n, key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + std::to_string(x));
    out = static_cast<T>(x);
  }
  void boolean(const std::string& key, bool& out) {
    const toml::node* n = take(key);
    if (!n) return;
    const auto* v = n->as_boolean();
    if (!v) fail(n, key, "expected true or false, got " + type_name(*n));
    out = v->get();
  }
  void string(const std::string& key, std::string& out) {
    const toml::node* n = take(key);
    if (!n) return;
    const auto* v = n->as_string();
    if (!v) fail(n, key, "expected a string, got " + type_name(*n));
    out = v->get();
  }
  /// A sub-table (inline or not); nullopt when absent.
  std::optional<TomlReader> table(const std::string& key) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    const auto* t = n->as_table();
    if (!t) fail(n, key, "expected a table, got " + type_name(*n));
    return TomlReader(*t, dotted(key), source_);
  }
  const toml::node* node(const std::string& key) const { return t_.get(key); }

  void finish() const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (!read_.count(key)) fail(&v, key, "unknown key");
    }
  }

 private:
  const toml::node* take(const std::string& key) {
    read_.insert(key);
    return t_.get(key);
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      default: return "a date/time";
    }
  }

  const toml::table& t_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> read_;
};

/// Parses `text` (InputError with the line on a syntax error).
inline toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(FileLoc{source, static_cast<int>(e.source().begin.line)}, std::string(e.description()));
  }
}

}  // namespace lvbrt::sim
