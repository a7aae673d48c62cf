// libFuzzer target for the PLY reader: any bytes either parse into a consistent mesh or throw
// InputError. Anything else escaping (other exceptions, crashes, sanitizer reports) is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/base/error.h"
#include "lvbrt/io/ply_reader.h"

namespace {

// Indices a parsed mesh hands to later stages must point into its lists.
void check_mesh(const lvbrt::MeshSource& mesh) {
  for (const lvbrt::MeshTriangle& tri : mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      if (tri.v[c] >= mesh.positions.size()) std::abort();
      if (tri.n[c] != lvbrt::kNoIndex && tri.n[c] >= mesh.normals.size()) std::abort();
      if (tri.t[c] != lvbrt::kNoIndex && tri.t[c] >= mesh.uvs.size()) std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  lvbrt::LoadStats stats;
  lvbrt::Diagnostics diagnostics;
  try {
    check_mesh(lvbrt::parse_ply(bytes, "fuzz.ply", stats, diagnostics));
  } catch (const lvbrt::InputError&) {
    // Rejected input is the expected outcome for most bytes.
  }
  return 0;
}
