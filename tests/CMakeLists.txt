# One GoogleTest binary per library module; every *_test.cpp under tests/<module>/ joins it.
include(GoogleTest)

# Test-only references shared by the modules' tests (the exact ray oracle uses GMP rationals).
add_library(lvbrt_test_support STATIC support/exact_ray.cpp support/ray_judge.cpp)
target_include_directories(lvbrt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvbrt_test_support PUBLIC lvbrt PkgConfig::GMPXX PRIVATE lvbrt_warnings)

function(lvbrt_module_tests module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(lvbrt_${module}_tests ${sources})
  target_link_libraries(lvbrt_${module}_tests PRIVATE lvbrt lvbrt_test_support lvbrt_warnings GTest::gtest_main GTest::gmock
    nlohmann_json::nlohmann_json)
  target_include_directories(lvbrt_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(lvbrt_${module}_tests PRIVATE LVBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(lvbrt_${module}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${module} ENVIRONMENT "LVBRT_CLI=$<TARGET_FILE:lvbrt_cli>")
endfunction()

foreach(module base geometry scene io accel lvb visibility render sim apps)
  lvbrt_module_tests(${module})
endforeach()
# The HDR tests read the written OpenEXR files back with OpenEXR itself.
target_link_libraries(lvbrt_render_tests PRIVATE OpenEXR::OpenEXR)
