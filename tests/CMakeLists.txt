find_package(GTest REQUIRED)
include(GoogleTest)

# unit: CPU only. gpu: needs a Vulkan device (lavapipe in CI). cli: runs the stochspec binary.
add_executable(stochspec_unit_tests test_stats.cpp test_io.cpp test_samplers.cpp test_reference.cpp test_experiment.cpp
                                    test_sampler_properties.cpp test_points_file.cpp test_theory.cpp)
target_link_libraries(stochspec_unit_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_unit_tests)
gtest_discover_tests(stochspec_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(stochspec_gpu_tests test_gpu_spectrum.cpp test_theory_gpu.cpp)
target_link_libraries(stochspec_gpu_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_gpu_tests)
gtest_discover_tests(stochspec_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT STOCHSPEC_VALIDATION=1 DISCOVERY_TIMEOUT 60)

add_executable(stochspec_cli_tests test_cli.cpp test_cli_points.cpp test_theory_cli.cpp test_render_cli.cpp
                                  test_bench_cli.cpp)
target_link_libraries(stochspec_cli_tests PRIVATE stochspec_core GTest::gtest_main)
target_compile_definitions(stochspec_cli_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>"
                           STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(stochspec_cli_tests stochspec)
stochspec_warnings(stochspec_cli_tests)
gtest_discover_tests(stochspec_cli_tests PROPERTIES LABELS cli ENVIRONMENT STOCHSPEC_VALIDATION=1 DISCOVERY_TIMEOUT 60)

# Formatting is part of the build's contract (.clang-format); CI fails on drift.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE formatted CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.cpp ${CMAKE_SOURCE_DIR}/host/*.h
       ${CMAKE_SOURCE_DIR}/tests/*.cpp ${CMAKE_SOURCE_DIR}/shaders/common/shared.h)
  add_test(NAME clang-format COMMAND ${CLANG_FORMAT} --dry-run -Werror ${formatted})
  set_tests_properties(clang-format PROPERTIES LABELS lint)
endif()

# Integration experiments (host/integrate): CPU twins and statistics, then the device stage.
add_executable(stochspec_integrate_tests test_integrate.cpp)
target_link_libraries(stochspec_integrate_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_integrate_tests)
gtest_discover_tests(stochspec_integrate_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(stochspec_integrate_gpu_tests test_integrate_gpu.cpp)
target_link_libraries(stochspec_integrate_gpu_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_integrate_gpu_tests)
gtest_discover_tests(stochspec_integrate_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT STOCHSPEC_VALIDATION=1
                     DISCOVERY_TIMEOUT 60)

# NUMERICS.md's hard cases for every accurate precision mode.
add_executable(stochspec_hard_tests test_hard_cases.cpp)
target_link_libraries(stochspec_hard_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_hard_tests)
gtest_discover_tests(stochspec_hard_tests PROPERTIES LABELS "hard;gpu" ENVIRONMENT STOCHSPEC_VALIDATION=1
                     DISCOVERY_TIMEOUT 60)

# Scene files and PNG output for the renderer (host/render/scene.cpp, host/io/png_file.cpp).
add_executable(stochspec_render_unit_tests test_scene.cpp test_effects.cpp)
target_link_libraries(stochspec_render_unit_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_render_unit_tests)
gtest_discover_tests(stochspec_render_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The renderer on the device: CPU twin, effects-drive-sampling contract, closed forms.
add_executable(stochspec_render_gpu_tests test_render_gpu.cpp)
target_link_libraries(stochspec_render_gpu_tests PRIVATE stochspec_core GTest::gtest_main)
stochspec_warnings(stochspec_render_gpu_tests)
gtest_discover_tests(stochspec_render_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT STOCHSPEC_VALIDATION=1
                     DISCOVERY_TIMEOUT 60)
