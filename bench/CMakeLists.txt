# Every bench/*_bench.cpp is one Google Benchmark program (build/bench/lvbrt_bench_<name>).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${name})
  add_executable(lvbrt_bench_${name} ${source})
  target_link_libraries(lvbrt_bench_${name} PRIVATE lvbrt lvbrt_warnings benchmark::benchmark embree)
  target_compile_definitions(lvbrt_bench_${name} PRIVATE LVBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
