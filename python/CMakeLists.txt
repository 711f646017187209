# rameno's Python module (docs/PYTHON.md): the package python/rameno/ and its compiled core
# _rameno (python/src/module.cpp, pybind11), laid out in ${PROJECT_BINARY_DIR}/python/rameno so
# that PYTHONPATH=build/python imports it from the build tree; `cmake --install` puts it into
# RAMENO_PYTHON_INSTALL_DIR.
set(pkg_dir ${PROJECT_BINARY_DIR}/python/rameno)

# NO_EXTRAS: no link-time optimisation of the module (it would add a minute of linking to every build).
pybind11_add_module(rameno_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(rameno_python PROPERTIES OUTPUT_NAME _rameno LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})
target_link_libraries(rameno_python PRIVATE rameno_cli_options rameno fmt::fmt rameno_warnings)
target_compile_definitions(rameno_python PRIVATE RAMENO_VERSION="${PROJECT_VERSION}")
if(RAMENO_CLI_PCH)
  target_precompile_headers(rameno_python PRIVATE <CLI/CLI.hpp> <pybind11/pybind11.h> <pybind11/numpy.h>
                            <Eigen/Dense> <Eigen/Geometry> <string> <vector>)
endif()

# The pure-Python part, copied next to the module on every build; _paths.py says where the
# bundled data is (the source tree's here, the installed share/rameno once installed).
set(py_srcs ${CMAKE_CURRENT_SOURCE_DIR}/rameno/__init__.py)
add_custom_command(OUTPUT ${pkg_dir}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py_srcs} ${pkg_dir}/
  DEPENDS ${py_srcs}
  COMMENT "rameno: the Python package in ${pkg_dir}")
add_custom_target(rameno_python_package ALL DEPENDS ${pkg_dir}/__init__.py)
add_dependencies(rameno_python rameno_python_package)
set(RAMENO_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the rameno Python package (relative to the prefix)")
set(RAMENO_PY_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
configure_file(_paths.py.in ${pkg_dir}/_paths.py @ONLY)
# Installed, the data is found relative to the package, so that any --prefix works.
file(RELATIVE_PATH rel_data /${RAMENO_PYTHON_INSTALL_DIR}/rameno /${CMAKE_INSTALL_DATADIR}/rameno)
set(RAMENO_PY_DATA_DIR "@PACKAGE@/${rel_data}")
configure_file(_paths.py.in ${PROJECT_BINARY_DIR}/python-install/_paths.py @ONLY)
install(TARGETS rameno_python LIBRARY DESTINATION ${RAMENO_PYTHON_INSTALL_DIR}/rameno)
install(FILES ${py_srcs} ${PROJECT_BINARY_DIR}/python-install/_paths.py DESTINATION ${RAMENO_PYTHON_INSTALL_DIR}/rameno)

# The Python tests (pytest) run from ctest, with the package from the build tree.
if(RAMENO_BUILD_TESTS AND GTest_FOUND)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR}/tests
            --confcutdir=${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RAMENO_CLI=$<TARGET_FILE:rameno_cli>;RAMENO_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg")
endif()
