# The swan CLI: main.cpp wires up the subcommands, one cmd_*.cpp each.
file(GLOB SWAN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(swan_cli ${SWAN_CLI_SOURCES})
set_target_properties(swan_cli PROPERTIES OUTPUT_NAME swan)
target_link_libraries(swan_cli PRIVATE swan::io swan::sim swan::analysis swan::wrist CLI11::CLI11 nlohmann_json::nlohmann_json swan_warnings)
target_include_directories(swan_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
swan_lto_program(swan_cli)
install(TARGETS swan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `swan reproduce` and `swan plot` find the Python package of this build tree.
target_compile_definitions(swan_cli PRIVATE SWAN_VERSION="${PROJECT_VERSION}"
                                            SWAN_BUILD_PYTHON_DIR="${PROJECT_BINARY_DIR}/python"
                                            SWAN_INSTALL_BIN_DIR="${CMAKE_INSTALL_FULL_BINDIR}")
# python/CMakeLists.txt adds SWAN_PYTHON3 and SWAN_INSTALL_PYTHON_DIR for `swan sweep`.
