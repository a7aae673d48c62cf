cmake_minimum_required(VERSION 3.25)
project(lvbrt VERSION 0.1.0 DESCRIPTION "LVB shadow-culling ray tracer" LANGUAGES CXX)

option(LVBRT_NATIVE "Compile for the host CPU (-march=native)" ON)
option(LVBRT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LVBRT_FUZZ "Build the libFuzzer targets (requires clang)" OFF)
option(LVBRT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LVBRT_BUILD_BENCH "Build the benchmarks" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# No fused multiply-add contraction: the watertight triangle test relies on a*b - c*d being
# exactly antisymmetric, and images must not depend on the CPU the build targets.
add_compile_options(-ffp-contract=off)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(warnings)
include(sanitizers)

find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)  # HDR output (render -o out.exr)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

include(lvbrt_module)

add_subdirectory(src/lvbrt)
add_subdirectory(apps/lvbrt)

if(LVBRT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)  # the tests' exact reference
  add_subdirectory(tests)
endif()
if(LVBRT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(LVBRT_FUZZ)
  add_subdirectory(fuzz)
endif()
