#pragma once
// Collects non-fatal warnings while loading or processing input. Each kind of warning is
// reported once, at its first location, with the number of times it occurred, so that a
// scene with 10,000 unnormalized normals prints one line, not 10,000.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "lvbrt/base/error.h"

namespace lvbrt {

class Diagnostics {
 public:
  struct Warning {
    std::string kind;     ///< stable identifier, e.g. "zero-area-triangle"
    FileLoc first;        ///< where it first occurred
    std::string message;  ///< the message of the first occurrence
    std::size_t count = 0;
  };

  /// Records one occurrence. The message of the first occurrence of a kind is kept.
  void warn(std::string_view kind, const FileLoc& where, std::string message);

  /// Number of occurrences of a kind (0 if it never occurred).
  std::size_t count(std::string_view kind) const;
  const std::vector<Warning>& warnings() const { return warnings_; }
  bool empty() const { return warnings_.empty(); }

  /// One line per kind: "file:line: warning: message (N times)".
  void print(std::ostream& out) const;

 private:
  std::vector<Warning> warnings_;  // few kinds: a linear search is fastest
};

}  // namespace lvbrt
