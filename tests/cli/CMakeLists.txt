# CLI tests run the real `swan` binary. Every *_test.cpp here is one GoogleTest executable.
file(GLOB SWAN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${SWAN_CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  swan_add_test(cli_${name} SOURCES ${src} LIBS swan::sim nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_${name} PRIVATE
    SWAN_CLI_PATH="$<TARGET_FILE:swan_cli>"
    SWAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWAN_VERSION="${PROJECT_VERSION}")
  add_dependencies(cli_${name} swan_cli)
endforeach()
