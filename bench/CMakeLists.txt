add_executable(lvbrt_bench_load load_bench.cpp)
target_link_libraries(lvbrt_bench_load PRIVATE lvbrt lvbrt_warnings benchmark::benchmark)
target_compile_definitions(lvbrt_bench_load PRIVATE LVBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
