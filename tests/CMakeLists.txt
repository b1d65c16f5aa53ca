find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(silt_tests
  test_main.cpp
  test_kernel.cpp
  test_neighbours.cpp
  test_scene.cpp
  test_io.cpp
  test_mass.cpp
  test_determinism.cpp
  test_hydrostatic.cpp
  test_dam_break.cpp
  test_boundaries.cpp
  test_granular.cpp
  test_porous.cpp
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
