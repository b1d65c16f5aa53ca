find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(silt_tests
  test_main.cpp
  ${CMAKE_SOURCE_DIR}/src/silt/app/thread_policy.cpp
  test_kernel.cpp
  test_conjugate_gradient.cpp
  test_neighbours.cpp
  test_scene.cpp
  test_io.cpp
  test_mass.cpp
  test_determinism.cpp
  test_dfsph.cpp
  test_viscosity.cpp
  test_stages.cpp
  test_scene_schema.cpp
  test_hydrostatic.cpp
  test_dam_break.cpp
  test_boundaries.cpp
  test_granular.cpp
  test_plastic.cpp
  test_porous.cpp
  test_pore_pressure.cpp
  test_checkpoint.cpp
  test_visual.cpp
)
target_link_libraries(silt_tests PRIVATE silt_visual GTest::gtest)
target_compile_definitions(silt_tests PRIVATE
  SILT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SILT_BINARY="$<TARGET_FILE:silt>")
add_dependencies(silt_tests silt)
gtest_discover_tests(silt_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)

# The Python module's tests (pytest, Debian's python3-pytest), against the
# command line built beside it. pytest exits non-zero when it collects no test.
if(SILT_PYTHON_BUILT)
  add_test(NAME Python.pytest
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python SILT_BINARY=$<TARGET_FILE:silt>
                   ${SILT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 600)
endif()

# The Blender add-on in real Blender (Debian's blender, headless): import a
# short run, render one small frame with Cycles on the CPU, check its pixels.
# Skipped (exit 77) where Blender is missing or cannot start.
add_test(NAME Blender.ImportAndRender
         COMMAND ${CMAKE_SOURCE_DIR}/tests/blender/run.sh $<TARGET_FILE:silt> ${CMAKE_BINARY_DIR}/blender_test
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(Blender.ImportAndRender PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
