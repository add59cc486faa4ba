# Google Benchmark suite. Each *_bench.cpp here is its own executable; `swan_benchmarks_smoke`
# in CTest runs each once for a minimal time so the benchmarks keep compiling and running.
file(GLOB SWAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${SWAN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE swan::sim swan::io swan::nav benchmark::benchmark swan_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  swan_lto_program(${name})
  if(SWAN_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(${name}_smoke PROPERTIES LABELS bench)
  endif()
endforeach()
