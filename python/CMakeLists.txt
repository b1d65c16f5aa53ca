# The Python module `silt` for Debian's own interpreter (/usr/bin/python3),
# built into build/python/silt: PYTHONPATH=build/python python3 -c "import silt".
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found (Debian: python3-pybind11 python3-dev): the Python module is not built")
  return()
endif()

set(SILT_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/silt)
pybind11_add_module(silt_python MODULE silt_module.cpp)
target_link_libraries(silt_python PRIVATE silt_visual)
set_target_properties(silt_python PROPERTIES OUTPUT_NAME _silt LIBRARY_OUTPUT_DIRECTORY ${SILT_PYTHON_PACKAGE})
configure_file(silt/__init__.py ${SILT_PYTHON_PACKAGE}/__init__.py COPYONLY)
set(SILT_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(SILT_PYTHON_BUILT ON PARENT_SCOPE)
