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

# The ROS node's command parsing (VehicleBridge::SetCommand, StartDock), without ROS.
add_executable(ros_command_fuzz ros_command_fuzz.cpp)
target_link_libraries(ros_command_fuzz PRIVATE swan_ros_bridge nlohmann_json::nlohmann_json swan_warnings)
target_compile_options(ros_command_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(ros_command_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
