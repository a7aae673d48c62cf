#pragma once
// What a light visibility bit of 0 does to a shadow test, in the renderer and in the
// simulator's Shadow Culling Unit alike.

#include <string>

namespace lvbrt {

/// off: trace every shadow ray; paper: bit 0 skips the ray and counts the light as visible;
/// exact: bit 0 tests only the triangles of the hit's own leaf (no other leaf can block).
enum class LvbMode { kOff, kPaper, kExact };
LvbMode parse_lvb_mode(const std::string& name);  // InputError for unknown names
const char* to_string(LvbMode mode);

}  // namespace lvbrt
