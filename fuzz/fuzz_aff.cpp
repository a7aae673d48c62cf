// libFuzzer target for the AFF reader: any bytes must either load or raise InputError.
// Includes are disabled (the fuzzer must not open files such as /dev/zero) and tessellation is
// kept small so that a fuzzed sphere count cannot exhaust memory.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lvbrt/base/error.h"
#include "lvbrt/io/aff_reader.h"
#include "lvbrt/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lvbrt::LoadOptions options;
  options.allow_includes = false;
  options.tessellation = 4;
  lvbrt::Diagnostics diagnostics;
  try {
    const lvbrt::SceneDescription d = lvbrt::read_aff_text(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.aff", options, diagnostics);
    // Evaluating the animation exercises the splines on whatever keys were accepted.
    const lvbrt::Scene s = lvbrt::snapshot(d, 0.5);
    (void)s.bounds();
  } catch (const lvbrt::InputError&) {
  }
  return 0;
}
