find_package(GTest REQUIRED)
include(GoogleTest)

# Every test writes its outputs under SWAN_TEST_OUTPUTS (its TMPDIR); the tests' own helpers keep
# them there (tests/support/test_outputs.hpp) and the last test, outputs_are_finite, checks that
# no output holds a non-finite number (scripts/check_outputs_finite.py, docs/reliability.md).
set(SWAN_TEST_OUTPUTS ${PROJECT_BINARY_DIR}/swan-test-outputs CACHE INTERNAL "")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME outputs_reset COMMAND ${CMAKE_COMMAND} -E rm -rf ${SWAN_TEST_OUTPUTS})
add_test(NAME outputs_make COMMAND ${CMAKE_COMMAND} -E make_directory ${SWAN_TEST_OUTPUTS})
add_test(NAME outputs_are_finite
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_outputs_finite.py ${SWAN_TEST_OUTPUTS})
set_tests_properties(outputs_reset PROPERTIES FIXTURES_SETUP swan_outputs_reset)
set_tests_properties(outputs_make PROPERTIES FIXTURES_SETUP swan_outputs FIXTURES_REQUIRED swan_outputs_reset)
set_tests_properties(outputs_are_finite PROPERTIES FIXTURES_CLEANUP swan_outputs LABELS unit)

# The repository's own rules (citations of docs/ resolve, size limits of files and functions;
# tests/repo). The C++ function sizes are read by clang-tidy from this tree's compile commands,
# once: not in the sanitizer build, which compiles the same sources.
set(swan_repo_env SWAN_SOURCE_DIR=${PROJECT_SOURCE_DIR})
if(NOT SWAN_SANITIZE)
  list(APPEND swan_repo_env SWAN_BUILD_DIR=${PROJECT_BINARY_DIR})
endif()
add_test(NAME repo_checks
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/repo)
set_tests_properties(repo_checks PROPERTIES ENVIRONMENT "${swan_repo_env}" LABELS unit)

# swan_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable registered with CTest.
function(swan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main swan_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit
    FIXTURES_REQUIRED swan_outputs ENVIRONMENT TMPDIR=${SWAN_TEST_OUTPUTS})
endfunction()

add_subdirectory(unit)
add_subdirectory(cli)
add_subdirectory(ros)

# The installed package works for a downstream project (find_package(swan)).
add_test(NAME install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
