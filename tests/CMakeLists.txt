find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per group. Labels: unit (CPU only), gpu (needs a Vulkan device: lavapipe in CI),
# cli (runs the stochspec binary), hard (the numerical hard cases, docs/numerics.md). Tests that open a device run with the
# validation layer on (STOCHSPEC_VALIDATION=1): any message it emits fails them.
function(stochspec_test name labels)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stochspec_core GTest::gtest_main)
  stochspec_warnings(${name})
  if(labels STREQUAL "unit")
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES ENVIRONMENT STOCHSPEC_VALIDATION=1 DISCOVERY_TIMEOUT 60)
    # Labels go on after discovery, on the list of tests it names: gtest_discover_tests flattens a list in
    # PROPERTIES, so "robustness;cli" would become one label and a stray property that swallows ENVIRONMENT.
    set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${script}" "set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
  endif()
endfunction()

stochspec_test(stochspec_unit_tests unit test_stats.cpp test_io.cpp test_samplers.cpp test_reference.cpp test_check.cpp
               test_experiment.cpp test_sampler_properties.cpp test_points_file.cpp test_theory.cpp
               test_exact_math.cpp)
stochspec_test(stochspec_gpu_tests gpu test_gpu_spectrum.cpp test_theory_gpu.cpp test_samplers_gpu.cpp)
stochspec_test(stochspec_cli_tests cli test_cli.cpp test_cli_newcomer.cpp test_cli_points.cpp test_theory_cli.cpp test_render_cli.cpp
               test_bench_cli.cpp)
target_compile_definitions(stochspec_cli_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>"
                           STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(stochspec_cli_tests stochspec)

# The same results on every llvmpipe code path (native, 128-bit vectors, SSE4.1 without AVX or FMA).
stochspec_test(stochspec_cross_path_tests "gpu;cli;crosspath" test_cross_path.cpp)
target_compile_definitions(stochspec_cross_path_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>"
                           STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(stochspec_cross_path_tests stochspec)

# Hostile input and interrupted runs, end to end through the binary: each case asserts the exit code, the
# one-line message and that the output folder holds nothing new.
stochspec_test(stochspec_robustness_tests "robustness;cli" test_robustness_input.cpp test_robustness_output.cpp)
target_compile_definitions(stochspec_robustness_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>"
                           STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(stochspec_robustness_tests stochspec)

# Shards, merges, checkpoints and device lists through the binary (docs/shards.md).
stochspec_test(stochspec_shard_tests "shard;cli" test_shard_cli.cpp test_shard_integrate.cpp test_shard_render.cpp
               test_render_resume.cpp test_shard_sheet.cpp)
target_compile_definitions(stochspec_shard_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>")
add_dependencies(stochspec_shard_tests stochspec)

# The Slurm job-array recipe against a real Slurm started by the test (tests/slurm/test_slurm.sh): fails, with
# the daemons' logs, when they cannot start.
add_test(NAME slurm.job_array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh $<TARGET_FILE:stochspec>
                                      ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm.job_array PROPERTIES LABELS slurm TIMEOUT 300)
# The viewer under an Xvfb server each test starts (docs/view.md); its own label, in the final ctest stage.
stochspec_test(stochspec_view_tests view test_view.cpp)
target_compile_definitions(stochspec_view_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>")
add_dependencies(stochspec_view_tests stochspec stochspec-view stochspec_view_wm)
# The minimise test's window manager (Xvfb has none; libX11 comes with GLFW's development package).
find_package(X11 REQUIRED)
add_executable(stochspec_view_wm test_view_wm.cpp)
target_link_libraries(stochspec_view_wm PRIVATE X11::X11)
stochspec_warnings(stochspec_view_wm)
target_compile_definitions(stochspec_view_tests PRIVATE STOCHSPEC_VIEW_WM="$<TARGET_FILE:stochspec_view_wm>")

# Integration experiments (host/integrate): CPU twins and statistics, then the device stage.
stochspec_test(stochspec_integrate_tests unit test_integrate.cpp)
stochspec_test(stochspec_integrate_gpu_tests gpu test_integrate_gpu.cpp)
# The Figure 6 hypotheses (experiments/fig6-hypotheses.toml): pieces, then a small run through the binary.
stochspec_test(stochspec_hypotheses_tests "integrate;cli" test_hypotheses.cpp)
target_compile_definitions(stochspec_hypotheses_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>"
                           STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(stochspec_hypotheses_tests stochspec)

# The numerical hard cases (docs/numerics.md, "Hard cases") for every accurate precision mode.
stochspec_test(stochspec_hard_tests "hard;gpu" test_hard_cases.cpp)
# The NUFFT path (docs/nufft.md): host numerics and CPU twin; on the device, every frequency against the direct
# sum, the hard cases, statistics and bitwise reruns.
stochspec_test(stochspec_nufft_unit_tests unit test_nufft_unit.cpp test_cost_model.cpp)
stochspec_test(stochspec_nufft_tests "hard;gpu" test_nufft.cpp)

# The renderer: scene files and effects on the CPU; on the device its CPU twin, the effects-drive-sampling
# contract and closed forms.
stochspec_test(stochspec_render_unit_tests unit test_scene.cpp test_effects.cpp)
stochspec_test(stochspec_render_gpu_tests gpu test_render_gpu.cpp)

# Spatial measures (host/measures): hand values, definitions and expectations on the CPU twin; the device against it.
stochspec_test(stochspec_measures_tests unit test_measures.cpp)
stochspec_test(stochspec_measures_gpu_tests gpu test_measures_gpu.cpp)
stochspec_test(stochspec_measures_cli_tests cli test_measures_cli.cpp)
target_compile_definitions(stochspec_measures_cli_tests PRIVATE STOCHSPEC_BINARY="$<TARGET_FILE:stochspec>")
add_dependencies(stochspec_measures_cli_tests stochspec)

# Crashers the fuzz targets found (fuzz/regressions/), each now the documented error.
stochspec_test(stochspec_fuzz_regression_tests unit test_fuzz_regressions.cpp)
target_compile_definitions(stochspec_fuzz_regression_tests PRIVATE STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The Python module (python/, docs/python.md) under pytest, against the binary of this build: label `python`
# only (the sanitizer build runs `unit|cli` and builds no module).
if(STOCHSPEC_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;STOCHSPEC_BINARY=$<TARGET_FILE:stochspec>;STOCHSPEC_VALIDATION=1")
endif()

# The numbers the docs quote from results/ are those of the committed files (tests/docs/check_numbers.py).
add_test(NAME docs.quoted_numbers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_numbers.py
                                          ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.quoted_numbers PROPERTIES LABELS lint)

# Formatting is part of the build's contract (.clang-format); CI fails on drift.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE formatted CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.cpp ${CMAKE_SOURCE_DIR}/host/*.h
       ${CMAKE_SOURCE_DIR}/tests/*.cpp ${CMAKE_SOURCE_DIR}/python/src/*.cpp ${CMAKE_SOURCE_DIR}/fuzz/*.cpp
       ${CMAKE_SOURCE_DIR}/fuzz/*.h
       ${CMAKE_SOURCE_DIR}/shaders/common/shared.h)
  add_test(NAME clang-format COMMAND ${CLANG_FORMAT} --dry-run -Werror ${formatted})
  set_tests_properties(clang-format PROPERTIES LABELS lint)
endif()

# `cmake --install` into a temporary prefix, then every verb from an empty folder (tests/installed_copy.sh).
add_test(NAME InstalledCopy.RunsEveryVerbFromAnEmptyFolder
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/installed_copy.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(InstalledCopy.RunsEveryVerbFromAnEmptyFolder PROPERTIES LABELS "cli;install"
                     ENVIRONMENT STOCHSPEC_VALIDATION=1)
