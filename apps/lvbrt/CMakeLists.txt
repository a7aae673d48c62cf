add_executable(lvbrt_cli main.cpp cmd_info.cpp cli_common.cpp)
set_target_properties(lvbrt_cli PROPERTIES OUTPUT_NAME lvbrt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(lvbrt_cli PRIVATE lvbrt lvbrt_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
