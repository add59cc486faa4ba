# Interface target carrying the project's warning and sanitizer flags (build-tree only effect).
add_library(swan_warnings INTERFACE)
target_compile_options(swan_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wconversion>
  $<BUILD_INTERFACE:$<$<BOOL:${SWAN_WERROR}>:-Werror>>)
if(SWAN_SANITIZE)
  target_compile_options(swan_warnings INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined>)
  target_link_options(swan_warnings INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()
