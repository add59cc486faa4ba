# Link-time optimisation of SWAN's programs (docs/performance.md "Link-time optimisation").
#
# The libraries are compiled to "fat" LTO objects: they carry the compiler's intermediate code for
# the programs that link with LTO (the swan CLI, the ROS node, the Python module, the benchmarks),
# and ordinary machine code for everything else (the test executables, downstream users of the
# installed libraries), so only the programs pay the LTO link. Release builds only; sanitizer and
# fuzzing builds never.
option(SWAN_LTO "Link-time optimisation of the swan programs (Release builds, GCC)" ON)
set(SWAN_LTO_ACTIVE OFF)
if(SWAN_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SWAN_SANITIZE AND NOT SWAN_FUZZ
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT swan_ipo_ok OUTPUT swan_ipo_why LANGUAGES CXX)
  if(swan_ipo_ok)
    set(SWAN_LTO_ACTIVE ON)
    # Archives of LTO objects need the LTO-aware archiver for their symbol index.
    set(CMAKE_AR "${CMAKE_CXX_COMPILER_AR}" CACHE FILEPATH "" FORCE)
    set(CMAKE_RANLIB "${CMAKE_CXX_COMPILER_RANLIB}" CACHE FILEPATH "" FORCE)
  else()
    message(STATUS "swan: no link-time optimisation (${swan_ipo_why})")
  endif()
endif()

# swan_lto_library(TARGET): compile TARGET's sources to fat LTO objects.
function(swan_lto_library target)
  if(SWAN_LTO_ACTIVE)
    target_compile_options(${target} PRIVATE -flto=auto -ffat-lto-objects)
  endif()
endfunction()

# swan_lto_program(TARGET): compile and link TARGET with link-time optimisation.
function(swan_lto_program target)
  if(SWAN_LTO_ACTIVE)
    target_compile_options(${target} PRIVATE -flto=auto)
    target_link_options(${target} PRIVATE -flto=auto)
  endif()
endfunction()
