# Python package `swan`: the pybind11 extension `_swan` plus the pure-Python package python/swan/.
#
# Build tree: ${CMAKE_CURRENT_BINARY_DIR}/swan/ holds a copy of python/swan/*.py and _swan*.so,
# so `PYTHONPATH=<build>/python /usr/bin/python3 -c "import swan"` works.
# Install: the package goes to ${CMAKE_INSTALL_PREFIX}/${SWAN_PYTHON_INSTALL_DIR}/swan.
if(NOT DEFINED Python3_EXECUTABLE)
  # Debian's numpy, matplotlib and pytest live with /usr/bin/python3 (README.md, "Layout": Debian packages only).
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the extension is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(SWAN_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the swan package, relative to CMAKE_INSTALL_PREFIX")

set(SWAN_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/swan)

pybind11_add_module(_swan MODULE NO_EXTRAS
  src/swan_module.cpp src/simulation_binding.cpp src/wrist_binding.cpp src/analysis_binding.cpp)
target_link_libraries(_swan PRIVATE swan::analysis swan::io swan::sim swan::wrist swan_warnings)
swan_lto_program(_swan)
set_target_properties(_swan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWAN_PY_PACKAGE_DIR})

# Copy the pure-Python part (and the typing files) next to the extension; re-copied on change.
# The sub-package swan/sweeps/ keeps its directory.
file(GLOB SWAN_PY_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/swan/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/swan/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/swan/py.typed)
file(GLOB SWAN_PY_SWEEPS_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swan/sweeps/*.py)
set(SWAN_PY_COPIES)
foreach(src ${SWAN_PY_FILES} ${SWAN_PY_SWEEPS_FILES})
  file(RELATIVE_PATH fname ${CMAKE_CURRENT_SOURCE_DIR}/swan ${src})
  set(dst ${SWAN_PY_PACKAGE_DIR}/${fname})
  get_filename_component(dst_dir ${dst} DIRECTORY)
  add_custom_command(OUTPUT ${dst}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dst_dir}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${dst}
    DEPENDS ${src}
    COMMENT "Copying python/swan/${fname}")
  list(APPEND SWAN_PY_COPIES ${dst})
endforeach()
add_custom_target(swan_python_package ALL DEPENDS ${SWAN_PY_COPIES})
add_dependencies(_swan swan_python_package)

# `swan sweep` (apps/swan/cmd_sweep.cpp) runs `-m swan.sweeps` with this interpreter and finds the
# package in the build tree (SWAN_BUILD_PYTHON_DIR) or here once installed.
target_compile_definitions(swan_cli PRIVATE
  SWAN_PYTHON3="${Python3_EXECUTABLE}"
  SWAN_INSTALL_PYTHON_DIR="${CMAKE_INSTALL_PREFIX}/${SWAN_PYTHON_INSTALL_DIR}")

install(TARGETS _swan LIBRARY DESTINATION ${SWAN_PYTHON_INSTALL_DIR}/swan)
install(FILES ${SWAN_PY_FILES} DESTINATION ${SWAN_PYTHON_INSTALL_DIR}/swan)
install(FILES ${SWAN_PY_SWEEPS_FILES} DESTINATION ${SWAN_PYTHON_INSTALL_DIR}/swan/sweeps)

# The distribution metadata, so that pip (`pip list`, `pip show swan`, importlib.metadata) sees the
# installed package, e.g. in a venv made with --system-site-packages and installed into with
# `cmake --install build/release --prefix VENV`. Also in the build tree, beside swan/.
set(SWAN_DIST_INFO ${CMAKE_CURRENT_BINARY_DIR}/swan-${PROJECT_VERSION}.dist-info)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/METADATA.in ${SWAN_DIST_INFO}/METADATA @ONLY)
file(WRITE ${SWAN_DIST_INFO}/INSTALLER "cmake\n")
file(WRITE ${SWAN_DIST_INFO}/top_level.txt "swan\n")
install(DIRECTORY ${SWAN_DIST_INFO} DESTINATION ${SWAN_PYTHON_INSTALL_DIR})

if(SWAN_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SWAN_CLI=$<TARGET_FILE:swan_cli>;SWAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;TMPDIR=${SWAN_TEST_OUTPUTS}"
    FIXTURES_REQUIRED swan_outputs
    TIMEOUT 900)
endif()
