// libFuzzer target for the class file reader (visibility/class_file.h): any bytes either decode
// into a table whose every lookup stays in range and ends, or throw InputError. The checksum
// in the last 8 bytes is set to the right value first, so that the fuzzer reaches the header
// and table checks behind it (a wrong checksum is refused before them; the tests cover that).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "lvbrt/base/error.h"
#include "lvbrt/visibility/class_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    const std::uint64_t sum = lvbrt::class_file_checksum(bytes);
    std::memcpy(bytes.data() + bytes.size() - sizeof sum, &sum, sizeof sum);
  }
  try {
    const lvbrt::ClassFile f = lvbrt::decode_classes(bytes, "fuzz.classes");
    // A few lookups per (triangle, light) reach every kind of part: corners, middle, edges.
    const lvbrt::ClassTable& t = f.table;
    for (std::size_t l = 0; l < t.light_count(); ++l)
      for (std::size_t i = 0; i < t.triangle_count(); ++i)
        for (const auto& [u, v] : {std::pair{0.1f, 0.1f}, {0.8f, 0.1f}, {0.1f, 0.8f}, {0.34f, 0.33f}, {0.5f, 0.5f}})
          (void)t.lookup(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(l), u, v);
  } catch (const lvbrt::InputError&) {
    // Rejected input is the expected outcome for most bytes.
  }
  return 0;
}
