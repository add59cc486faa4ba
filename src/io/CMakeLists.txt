# swan::io: scenario YAML (yaml-cpp is a PRIVATE dependency: no yaml-cpp type in an installed
# header), resolved YAML, key reference, CSV and atomic output directories.
swan_add_library(io
  SOURCES params_text.cpp yaml_load.cpp yaml_document.cpp output.cpp scenario_io.cpp run_output.cpp
  PUBLIC_DEPS swan::sim
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)

# Built-in presets: the paper's scenarios embedded at build time.
file(GLOB SWAN_PAPER_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/paper/*.yaml)
set(SWAN_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/paper_presets.cpp)
add_custom_command(OUTPUT ${SWAN_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PROJECT_SOURCE_DIR}/scenarios/paper -DOUT=${SWAN_PRESETS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  DEPENDS ${SWAN_PAPER_SCENARIOS} ${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  COMMENT "Embedding scenarios/paper/*.yaml")
target_sources(swan_io PRIVATE presets.cpp ${SWAN_PRESETS_CPP})
