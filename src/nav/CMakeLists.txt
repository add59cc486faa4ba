# The navigation filter: vehicle side, depends on common only (never on plant or sim).
# Every .cpp in this folder belongs to swan::nav.
file(GLOB SWAN_NAV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
swan_add_library(nav
  SOURCES ${SWAN_NAV_SOURCES}
  PUBLIC_DEPS swan::common)
