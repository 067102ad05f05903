# Compiles GLSL compute shaders to SPIR-V at build time (includes tracked through glslang's depfile) and
# embeds every module into a static library, so the binary runs from anywhere.
#   stochspec_add_shaders(<target> <file.comp>...)
# Generated: embedded_shaders.cpp with a table {name, words, count}; name is the file stem ("outer_product").
function(stochspec_add_shaders target)
  set(spv_files)
  set(names)
  foreach(src IN LISTS ARGN)
    get_filename_component(name ${src} NAME_WE)
    set(spv ${CMAKE_CURRENT_BINARY_DIR}/shaders/${name}.spv)
    set(dep ${CMAKE_CURRENT_BINARY_DIR}/shaders/${name}.d)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
      COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.2
              -I${CMAKE_SOURCE_DIR}/shaders/common --depfile ${dep} -o ${spv} ${CMAKE_SOURCE_DIR}/${src}
      MAIN_DEPENDENCY ${CMAKE_SOURCE_DIR}/${src}
      DEPFILE ${dep}
      COMMENT "glslang ${src}"
      VERBATIM)
    list(APPEND spv_files ${spv})
    list(APPEND names ${name})
  endforeach()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} "-DNAMES=${names}" "-DFILES=${spv_files}"
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
    DEPENDS ${spv_files} ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
    COMMENT "embedding SPIR-V"
    VERBATIM)
  add_library(${target} STATIC ${out})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR}/host)
endfunction()
