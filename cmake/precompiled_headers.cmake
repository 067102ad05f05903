# Precompiled headers for the verbs (stochspec_app), whose every file includes CLI11 (header-only in Debian):
# about 9 s of compiling per file that includes it; with it precompiled, and line tables only (scripts/build.sh),
# such a file compiles in 40 % of the time. Only there: where GCC 12 inlines libstdc++ from a precompiled header
# it reports its false -Warray-bounds and -Wstringop-overflow errors in std::string's operator+ (GCC bugs
# 105329, 105651), and the other targets' files gain less. STOCHSPEC_PCH=OFF compiles every file from its own
# includes, which is how to check that it names all it uses.
option(STOCHSPEC_PCH "Precompile the CLI11, nlohmann/json and toml++ headers for the verbs" ON)

# ccache caches the files that use a precompiled header only with this sloppiness (ccache manual,
# "Precompiled headers").
if(STOCHSPEC_PCH AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

# The headers TARGET precompiles, for targets of several files (a one-file target would compile them anyway).
function(stochspec_pch target)
  if(STOCHSPEC_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
