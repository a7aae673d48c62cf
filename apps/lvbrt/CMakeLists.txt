# The CLI: main.cpp, shared helpers, and one cmd_<name>.cpp per subcommand.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lvbrt_cli main.cpp cli_common.cpp kd_options.cpp ${command_sources})
set_target_properties(lvbrt_cli PROPERTIES OUTPUT_NAME lvbrt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(lvbrt_cli PRIVATE lvbrt lvbrt_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
