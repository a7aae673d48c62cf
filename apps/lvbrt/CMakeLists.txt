# The CLI: main.cpp, shared helpers, and one cmd_<name>.cpp per subcommand.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lvbrt_cli main.cpp cli_common.cpp cli_outputs.cpp progress.cpp build_info.cpp kd_options.cpp lvb_options.cpp
  ${command_sources})
set_target_properties(lvbrt_cli PROPERTIES OUTPUT_NAME lvbrt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(lvbrt_cli PRIVATE lvbrt lvbrt_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

# The git commit, refreshed at every build (cmake/build_info.cmake); only build_info.cpp uses it.
find_package(Git QUIET)
set(LVBRT_GIT_COMMIT "" CACHE STRING "Commit recorded in the binary when git cannot tell (source tarballs)")
set(build_info_header ${CMAKE_CURRENT_BINARY_DIR}/generated/lvbrt_build_info.h)
add_custom_target(lvbrt_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_header}
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -DGIT_COMMIT=${LVBRT_GIT_COMMIT}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_header}
  VERBATIM)
add_dependencies(lvbrt_cli lvbrt_build_info)
target_include_directories(lvbrt_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
