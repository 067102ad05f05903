# libFuzzer targets, one per parser (scripts/fuzz.sh runs them). Only the parsers are built, instrumented for
# coverage, with toml++ compiled in header-only mode so that its parser is instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "STOCHSPEC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(src ${CMAKE_SOURCE_DIR}/host)
add_library(stochspec_parsers STATIC
  ${src}/common/rng.cpp
  ${src}/common/limits.cpp
  ${src}/samplers/sampler_key.cpp
  ${src}/io/toml_fields.cpp
  ${src}/io/experiment.cpp
  ${src}/measures/measures.cpp
  ${src}/io/suite_data.cpp
  ${src}/io/atomic_file.cpp
  ${src}/io/points_file.cpp
  ${src}/spectrum/stats.cpp
  ${src}/spectrum/cost_model.cpp
  ${src}/theory/jitter_theory.cpp
  ${src}/theory/theory_experiment.cpp
  ${src}/integrate/integrands.cpp
  ${src}/integrate/integrate_experiment.cpp
  ${src}/integrate/hypotheses.cpp
  ${src}/integrate/convergence.cpp
  ${src}/render/geometry.cpp
  ${src}/render/scene.cpp
  ${src}/render/sheet.cpp
  ${src}/render/pixel_stats.cpp
  ${src}/spectrum/accumulator.cpp
  ${src}/shard/shard.cpp
  ${src}/shard/state_file.cpp
  ${src}/shard/merge.cpp
  ${src}/shard/integrate_checkpoint.cpp
  ${src}/shard/render_checkpoint.cpp
)
get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(stochspec_parsers PUBLIC ${src} ${CMAKE_SOURCE_DIR}/shaders/common ${toml_include})
# toml++'s internal assertions are off (TOML_ASSERT(x) becomes (void)(x)), as in Debian's release build of it that
# stochspec links: 3.3.0 asserts on some malformed table headers ("[[[1]]]") that it then reports as a parse
# error (marzer/tomlplusplus#301).
target_compile_definitions(stochspec_parsers PUBLIC TOML_HEADER_ONLY=1 "TOML_ASSERT=(void)")
target_compile_options(stochspec_parsers PUBLIC -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=all -fno-omit-frame-pointer
                       -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/ubsan_ignore.txt)
target_link_libraries(stochspec_parsers PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(stochspec_parsers PRIVATE STOCHSPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
stochspec_warnings(stochspec_parsers)

set(targets experiment theory integrate scene sheet points sampler_key cost_model state)
foreach(name ${targets})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE stochspec_parsers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  stochspec_warnings(fuzz_${name})
  list(APPEND fuzzers fuzz_${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzzers})
