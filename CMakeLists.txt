cmake_minimum_required(VERSION 3.25)
project(stochspec VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(STOCHSPEC_WERROR "Treat compiler warnings as errors" ON)
option(STOCHSPEC_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(STOCHSPEC_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# The CPU twins round every fp64 operation as the shaders do (host/common/exact_math.h): no fused multiply-adds.
add_compile_options(-ffp-contract=off)

include(cmake/warnings.cmake)
include(cmake/precompiled_headers.cmake)
include(cmake/shaders.cmake)
include(cmake/vkfft.cmake)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# The Python module (python/, docs/python.md), linked against the same stochspec_core as the binary, which is then
# compiled position-independent. ON when Python's headers and pybind11 are found (not in the sanitizer and fuzz
# builds). The main build uses Debian's interpreter unless told otherwise (-DPython_EXECUTABLE=…):
# scripts/install-deps.sh gives it numpy and pytest, which the module's tests (label `python`) need.
# `pip install ./python` (scikit-build-core) sets SKBUILD and builds only the module.
if(NOT SKBUILD AND NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG)
endif()
set(python_default OFF)
if(Python_FOUND AND pybind11_FOUND AND NOT STOCHSPEC_SANITIZE AND NOT STOCHSPEC_FUZZ)
  set(python_default ON)
endif()
option(STOCHSPEC_PYTHON "Build the Python module (python/) against stochspec_core" ${python_default})
if(SKBUILD)
  set(STOCHSPEC_PYTHON ON)
endif()
if(STOCHSPEC_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# The commit is read at every build, not at configure time (cmake/git_commit.cmake).
set(git_commit_cpp ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(stochspec_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${git_commit_cpp} -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${git_commit_cpp}
  COMMENT "reading the git commit")

stochspec_add_shaders(stochspec_shaders
  shaders/samplers/stratified.comp
  shaders/samplers/random.comp
  shaders/samplers/sequences.comp
  shaders/integrate/evaluate.comp
  shaders/bench/fma_peak.comp
  shaders/render/render.comp
  # The viewer's display passes (shaders/view/display.comp).
  "shaders/view/display.comp|display_image|SS_VIEW_IMAGE"
  "shaders/view/display.comp|display_rings|SS_VIEW_RINGS"
  "shaders/view/display.comp|display_legend|SS_VIEW_LEGEND"
  "shaders/view/display.comp|display_text|SS_VIEW_TEXT"
  # Precision variants (shaders/common/precision.glsl; README, "Precision modes").
  "shaders/spectrum/phasors.comp|phasors_exact32"
  "shaders/spectrum/phasors.comp|phasors_naive32|SS_NAIVE"
  "shaders/spectrum/phasors.comp|phasors_fp64|SS_TABLE64"
  "shaders/spectrum/outer_product.comp|outer_product_s32"
  "shaders/spectrum/outer_product.comp|outer_product_s64|SS_SPECTRUM64"
  "shaders/spectrum/outer_product.comp|outer_product_fp64|SS_TABLE64+SS_SPECTRUM64"
  "shaders/spectrum/accumulate.comp|accumulate_s32"
  "shaders/spectrum/accumulate.comp|accumulate_s64|SS_SPECTRUM64"
  shaders/measures/pairs.comp
  # The NUFFT path (docs/nufft.md): fp32 or fp64 kernel and fine grid; spectra in the mode's precision.
  "shaders/spectrum/nufft_bin.comp|nufft_bin_count|SS_BIN_COUNT"
  "shaders/spectrum/nufft_bin.comp|nufft_bin_scan|SS_BIN_SCAN"
  "shaders/spectrum/nufft_bin.comp|nufft_bin_scatter|SS_BIN_SCATTER"
  "shaders/spectrum/nufft_spread.comp|nufft_spread_fp32"
  "shaders/spectrum/nufft_spread.comp|nufft_spread_fp64|SS_NUFFT64"
  "shaders/spectrum/nufft_convert.comp|nufft_convert_fp32"
  "shaders/spectrum/nufft_convert.comp|nufft_convert_fp64|SS_NUFFT64"
  "shaders/spectrum/nufft_crop.comp|nufft_crop_fp32"
  "shaders/spectrum/nufft_crop.comp|nufft_crop_fp64|SS_NUFFT64"
  "shaders/spectrum/nufft_deconvolve.comp|nufft_deconvolve_s32"
  "shaders/spectrum/nufft_deconvolve.comp|nufft_deconvolve_s64|SS_SPECTRUM64"
  "shaders/spectrum/nufft_deconvolve.comp|nufft_deconvolve_fp64|SS_NUFFT64+SS_SPECTRUM64"
)

add_library(stochspec_core STATIC
  host/common/rng.cpp
  host/common/exact_math.cpp
  host/common/limits.cpp
  host/vk/context.cpp
  host/vk/buffer.cpp
  host/vk/program.cpp
  host/vk/timer.cpp
  host/samplers/sampler_key.cpp
  host/samplers/cpu_samplers.cpp
  host/samplers/poisson.cpp
  host/samplers/gpu_samplers.cpp
  host/spectrum/stats.cpp
  host/spectrum/accumulator.cpp
  host/shard/shard.cpp
  host/shard/state_file.cpp
  host/shard/merge.cpp
  host/shard/integrate_checkpoint.cpp
  host/shard/render_checkpoint.cpp
  host/spectrum/reference.cpp
  host/spectrum/gpu_spectrum.cpp
  host/spectrum/nufft.cpp
  host/spectrum/cost_model.cpp
  host/spectrum/nufft_gpu.cpp
  host/spectrum/nufft_fft.cpp
  host/spectrum/check.cpp
  host/measures/measures.cpp
  host/measures/gpu_measures.cpp
  host/measures/measure_files.cpp
  host/io/atomic_file.cpp
  host/io/spectrum_files.cpp
  host/io/points_file.cpp
  host/io/manifest.cpp
  host/io/experiment.cpp
  host/io/toml_fields.cpp
  host/io/file_kind.cpp
  host/io/suite_data.cpp
  host/io/npy.cpp
  host/io/png_file.cpp
  host/io/image_files.cpp
  host/render/scene.cpp
  host/render/sheet.cpp
  host/bench/bench.cpp
  host/theory/jitter_theory.cpp
  host/theory/theory_experiment.cpp
  host/theory/theory_files.cpp
  host/integrate/integrands.cpp
  host/integrate/gpu_integrate.cpp
  host/integrate/convergence.cpp
  host/integrate/hypotheses.cpp
  host/integrate/predict.cpp
  host/integrate/integrate_experiment.cpp
  host/integrate/integrate_report.cpp
  host/render/geometry.cpp
  host/render/effects.cpp
  host/render/cpu_render.cpp
  host/render/gpu_render.cpp
  host/render/render_files.cpp
  host/render/pixel_stats.cpp
  host/render/render_shards.cpp
  ${git_commit_cpp}
)
add_dependencies(stochspec_core stochspec_git_commit)
target_include_directories(stochspec_core PUBLIC host shaders/common)
target_compile_definitions(stochspec_core PUBLIC STOCHSPEC_VERSION="${PROJECT_VERSION}")
# Experiment files choose plot scripts by name from here (io/experiment.h, suitePlotScript).
target_compile_definitions(stochspec_core PRIVATE STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(stochspec_core PUBLIC stochspec_shaders Vulkan::Vulkan glm::glm OpenEXR::OpenEXR
  CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads PNG::PNG ZLIB::ZLIB)
target_link_libraries(stochspec_core PRIVATE stochspec_vkfft)
stochspec_warnings(stochspec_core)

# The verbs, shared by the stochspec binary and the viewer (which saves what `spectrum` writes).
add_library(stochspec_app STATIC
  host/app/progress.cpp
  host/app/cmd_devices.cpp
  host/app/cmd_spectrum.cpp
  host/app/cmd_run.cpp
  host/app/cmd_bench.cpp
  host/app/plot_script.cpp
  host/app/options.cpp
  host/app/cmd_analyze.cpp
  host/app/cmd_points.cpp
  host/app/cmd_theory.cpp
  host/app/cmd_integrate.cpp
  host/app/cmd_render.cpp
  host/app/cmd_merge.cpp
  host/app/cmd_measure.cpp
  host/app/spectrum_job.cpp
  host/app/cmd_view.cpp
)
target_link_libraries(stochspec_app PUBLIC stochspec_core)
stochspec_warnings(stochspec_app)
stochspec_pch(stochspec_app <CLI/CLI.hpp> <nlohmann/json.hpp> <toml++/toml.h>)

add_executable(stochspec host/app/main.cpp)
target_link_libraries(stochspec PRIVATE stochspec_app)
stochspec_warnings(stochspec)

# The live viewer: its own executable, because GLFW links libX11 and the headless verbs must load no X library.
# `stochspec view` execs it from beside itself (host/app/cmd_view.cpp).
if(NOT SKBUILD)
  find_package(glfw3 REQUIRED)
  add_executable(stochspec-view host/view/main.cpp host/view/viewer.cpp host/view/present.cpp
                 host/view/image_worker.cpp)
  target_link_libraries(stochspec-view PRIVATE stochspec_app glfw)
  stochspec_warnings(stochspec-view)
  add_dependencies(stochspec stochspec-view)
endif()

# `cmake --install build --prefix P`: the binaries, and the data they find next to them (io/suite_data.h): the
# experiment files, scenes and plot scripts, and the bench's plot script.
if(NOT SKBUILD)
  install(TARGETS stochspec stochspec-view RUNTIME DESTINATION bin)
  install(DIRECTORY experiments DESTINATION share/stochspec)
  install(FILES bench/plot_pareto.py DESTINATION share/stochspec/bench)
endif()

if(STOCHSPEC_PYTHON)
  add_subdirectory(python)
endif()

if(STOCHSPEC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SKBUILD)
  set(BUILD_TESTING OFF CACHE BOOL "" FORCE)  # a wheel holds the module alone
endif()
include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
