# `import fastsim`: the pybind11 extension (_core) next to the pure-Python package files, assembled in
# build/python/fastsim so that PYTHONPATH=build/python imports the build tree. Built only when pybind11
# is found (apt-get install pybind11-dev); the sanitizer and fuzz builds never reach this file.
# The interpreter the module is built for: the system's (Debian's numpy and torch live there), not the
# first python3 on PATH. -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "pybind11 or Python 3 not found: the fastsim Python module is not built")
  return()
endif()

set(FASTSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the built fastsim package")
# NO_EXTRAS: no link-time optimisation of the bindings (thin glue; it only slowed the link and warned)
pybind11_add_module(_core NO_EXTRAS
  src/module.cpp
  src/options.cpp
  src/py_common.cpp
  src/py_vec_env.cpp
  src/py_reference.cpp
  src/py_network.cpp
  src/py_policy.cpp
  src/py_simulation.cpp
  src/py_timing.cpp
  src/py_sampler.cpp
)
target_link_libraries(_core PRIVATE fastsim_ppo)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FASTSIM_PYTHON_DIR}/fastsim)

# The package's Python files, copied on every build so that edits show up in build/python.
file(GLOB FASTSIM_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fastsim/*.py)
add_custom_target(fastsim_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FASTSIM_PYTHON_DIR}/fastsim
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FASTSIM_PY_FILES} ${FASTSIM_PYTHON_DIR}/fastsim
  DEPENDS ${FASTSIM_PY_FILES}
  COMMENT "fastsim Python package in ${FASTSIM_PYTHON_DIR}")
add_dependencies(_core fastsim_python)
