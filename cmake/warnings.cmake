# Interface target carrying the project's warning flags and the CPU target flag.
add_library(lvbrt_warnings INTERFACE)
target_compile_options(lvbrt_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
  -Wimplicit-fallthrough -Wnull-dereference)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports -Wrestrict false positives inside libstdc++ for `"literal" + std::string`
  # at -O3 (GCC bug 105651).
  target_compile_options(lvbrt_warnings INTERFACE -Wno-restrict)
endif()
if(LVBRT_NATIVE)
  target_compile_options(lvbrt_warnings INTERFACE -march=native)
endif()
