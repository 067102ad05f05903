# Warnings as errors (STOCHSPEC_WERROR) and optional sanitizers, applied per target.
function(stochspec_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                           -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                                           # Vulkan structs are initialized as {sType} and filled field by field.
                                           -Wno-missing-field-initializers)
  # GCC 12 reports false -Wrestrict errors inside std::string's operator+ at -O3 (GCC bug 105651), which
  # broke Release builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(STOCHSPEC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(STOCHSPEC_SANITIZE)
    # No recovery: undefined behaviour fails the run like an ASan report (scripts/sanitize.sh).
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all)
  endif()
endfunction()
