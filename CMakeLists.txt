cmake_minimum_required(VERSION 3.25)
project(swan VERSION 0.1.0 DESCRIPTION "Vectored-thruster AUV simulation and control" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SWAN_BUILD_TESTS "Build the test suite" ON)
option(SWAN_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(SWAN_BUILD_PYTHON "Build the pybind11 extension" ON)
option(SWAN_WERROR "Treat warnings as errors" OFF)
option(SWAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWAN_FUZZ "Build the libFuzzer targets (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SwanWarnings)
include(SwanLto)
include(GNUInstallDirs)

# One Python for the bindings, the Python tests and the repository checks: Debian's, where numpy,
# matplotlib and pytest live (README.md, "Layout": Debian packages only), unless the user names another.
if(NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings and the Python tests")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# One helper so every layer is declared, warned, exported and installed the same way.
function(swan_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(swan_${name} ${ARG_SOURCES})
  add_library(swan::${name} ALIAS swan_${name})
  set_target_properties(swan_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME swan_${name})
  target_include_directories(swan_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(swan_${name} PUBLIC cxx_std_20)
  target_link_libraries(swan_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} swan_warnings)
  swan_lto_library(swan_${name})
  install(TARGETS swan_${name} EXPORT swanTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

add_subdirectory(src/common)
add_subdirectory(src/wrist)
add_subdirectory(src/plant)
add_subdirectory(src/nav)
add_subdirectory(src/control)
add_subdirectory(src/sim)
add_subdirectory(src/analysis)
add_subdirectory(src/io)
add_subdirectory(apps/swan)
add_subdirectory(apps/swan_ros)  # the ROS 1 node, when Debian's roscpp is there (docs/ros.md)

if(SWAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SWAN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(SWAN_BUILD_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

# Installed package: headers, libraries and swanConfig.cmake for find_package(swan).
install(DIRECTORY include/swan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS swan_warnings EXPORT swanTargets)
install(EXPORT swanTargets NAMESPACE swan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swan)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/swanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/swanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swanConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/swanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swan)
