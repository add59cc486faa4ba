# libFuzzer targets (configure with the `fuzz` preset: clang, SWAN_FUZZ=ON). The preset compiles
# every SWAN library with -fsanitize=fuzzer-no-link,address,undefined (coverage + sanitizers);
# only the fuzz executable links the libFuzzer driver.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SWAN_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
endif()

foreach(target scenario_fuzz override_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE swan::io swan::sim swan_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
