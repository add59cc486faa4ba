# The vehicle side's controller: depends on wrist, nav (the onboard controller runs the filter)
# and common only, never on plant. Every .cpp in this folder belongs to swan::control.
file(GLOB SWAN_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
swan_add_library(control
  SOURCES ${SWAN_CONTROL_SOURCES}
  PUBLIC_DEPS swan::wrist swan::nav)
