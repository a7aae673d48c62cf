# libFuzzer targets; configure with clang and -DLVBRT_FUZZ=ON (see .ci/run).
foreach(target aff ply)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE lvbrt_io)  # the parsers only: keeps the clang build short
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
