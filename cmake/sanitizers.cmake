# LVBRT_SANITIZE adds ASan + UBSan to every target (used by the CI's Debug build).
# LVBRT_FUZZ instruments the library for libFuzzer (fuzz targets add -fsanitize=fuzzer).
if(LVBRT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LVBRT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LVBRT_FUZZ=ON needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # -UNDEBUG: the library's assertions are part of what a fuzz run checks.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()
