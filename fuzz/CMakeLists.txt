# libFuzzer targets; configure with clang and -DLVBRT_FUZZ=ON (see .ci/run).
# The scene parsers link only lvbrt_io, which keeps the clang build short; the memory-trace
# and memory-configuration targets link the simulator, since they replay what they parse;
# the class file reader links lvbrt_visibility.
foreach(target aff ply obj)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE lvbrt_io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(target trace sim_config)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE lvbrt_sim)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_classes fuzz_classes.cpp)
target_link_libraries(fuzz_classes PRIVATE lvbrt_visibility)
target_link_options(fuzz_classes PRIVATE -fsanitize=fuzzer)
