// libFuzzer target for the OBJ reader: any bytes either load into meshes whose indices point
// into their own lists, or raise InputError. Material libraries are disabled (the fuzzer must
// not open files); anything else escaping (other exceptions, crashes, sanitizer reports) is a
// bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/base/error.h"
#include "lvbrt/io/obj_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lvbrt::LoadOptions options;
  options.allow_includes = false;
  lvbrt::SceneDescription scene;
  lvbrt::Diagnostics diagnostics;
  try {
    lvbrt::parse_obj(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.obj", "", options, scene,
                     diagnostics);
  } catch (const lvbrt::InputError&) {
    return 0;  // rejected input is the expected outcome for most bytes
  }
  for (const lvbrt::MeshSource& mesh : scene.meshes) {
    if (mesh.material >= scene.materials.size()) std::abort();
    for (const lvbrt::MeshTriangle& tri : mesh.triangles)
      for (int c = 0; c < 3; ++c) {
        if (tri.v[c] >= mesh.positions.size()) std::abort();
        if (tri.n[c] != lvbrt::kNoIndex && tri.n[c] >= mesh.normals.size()) std::abort();
        if (tri.t[c] != lvbrt::kNoIndex && tri.t[c] >= mesh.uvs.size()) std::abort();
      }
  }
  return 0;
}
