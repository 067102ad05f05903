# Compiles GLSL compute shaders to SPIR-V at build time (includes tracked through glslang's depfile) and
# embeds every module into a static library, so the binary runs from anywhere.
#   stochspec_add_shaders(<target> <item>...)   item: file.comp, or "file.comp|name|DEF1+DEF2" for a variant
# Generated: embedded_shaders.cpp with a table {name, words, count}; name is the file stem ("outer_product")
# or the variant's name; and generated/sequence_tables.{glsl,h}, the index-based strategies' tables from
# shaders/samplers/sequence_tables.txt (cmake/sequence_tables.cmake) for the shaders and, through <target>'s
# include path, the CPU twin.
function(stochspec_add_shaders target)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(tables_source ${CMAKE_SOURCE_DIR}/shaders/samplers/sequence_tables.txt)
  set(tables_glsl ${generated}/sequence_tables.glsl)
  set(tables_h ${generated}/sequence_tables.h)
  add_custom_command(
    OUTPUT ${tables_glsl} ${tables_h}
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${tables_source} -DGLSL=${tables_glsl} -DCPP=${tables_h}
            -P ${CMAKE_SOURCE_DIR}/cmake/sequence_tables.cmake
    DEPENDS ${tables_source} ${CMAKE_SOURCE_DIR}/cmake/sequence_tables.cmake
    COMMENT "generating the sequence tables"
    VERBATIM)
  set(spv_files)
  set(names)
  foreach(item IN LISTS ARGN)
    string(REPLACE "|" ";" parts "${item}")
    list(GET parts 0 src)
    get_filename_component(name ${src} NAME_WE)
    set(defines)
    list(LENGTH parts count)
    if(count GREATER 1)
      list(GET parts 1 name)
    endif()
    if(count GREATER 2)
      list(GET parts 2 defs)
      string(REPLACE "+" ";" defs "${defs}")
      foreach(d IN LISTS defs)
        list(APPEND defines -D${d})
      endforeach()
    endif()
    set(spv ${CMAKE_CURRENT_BINARY_DIR}/shaders/${name}.spv)
    set(dep ${CMAKE_CURRENT_BINARY_DIR}/shaders/${name}.d)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
      COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.2 ${defines}
              -I${CMAKE_SOURCE_DIR}/shaders/common -I${generated} --depfile ${dep} -o ${spv} ${CMAKE_SOURCE_DIR}/${src}
      # The generated include must exist before glslang's first run writes the depfile that names it.
      DEPENDS ${CMAKE_SOURCE_DIR}/${src} ${tables_glsl}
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
  # The header as a source: whatever links <target> compiles after it is generated.
  add_library(${target} STATIC ${out} ${tables_h})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR}/host ${generated})
endfunction()
