# VkFFT (Debian libvkfft-dev, header only, Vulkan backend) for the NUFFT path (host/spectrum/nufft_fft.cpp).
# Debian 12's vkFFT.h (1.2.26) fills glslang_resource_t positionally, and glslang 12 added nine mesh-shader
# fields (max_mesh_*_ext) after max_mesh_view_count_nv: the initializer then puts maxDualSourceDrawBuffersEXT
# and the limits block into the wrong fields and does not compile (upstream VkFFT issue #81). At configure
# time we write a copy of the system header into the build tree with the nine missing values inserted; the
# repository holds no copy of VkFFT. Defines the interface target stochspec_vkfft.
find_file(VKFFT_HEADER vkFFT.h PATHS /usr/include REQUIRED)
find_package(glslang REQUIRED)
find_file(GLSLANG_C_INTERFACE glslang/Include/glslang_c_interface.h REQUIRED)

file(READ ${VKFFT_HEADER} vkfft_text)
file(READ ${GLSLANG_C_INTERFACE} glslang_text)
set(vkfft_anchor "/* .maxMeshViewCountNV = */ 4,")
string(FIND "${glslang_text}" "max_mesh_view_count_ext" glslang_has_ext)
string(FIND "${vkfft_text}" "maxMeshViewCountEXT" vkfft_has_ext)
if(glslang_has_ext GREATER -1 AND vkfft_has_ext EQUAL -1)
  # The values glslang's own default resource limits use for the EXT mesh fields.
  string(CONCAT vkfft_fields "${vkfft_anchor}\n"
         "\t\t\t\t/* .maxMeshOutputVerticesEXT = */ 256,\n"
         "\t\t\t\t/* .maxMeshOutputPrimitivesEXT = */ 256,\n"
         "\t\t\t\t/* .maxMeshWorkGroupSizeX_EXT = */ 128,\n"
         "\t\t\t\t/* .maxMeshWorkGroupSizeY_EXT = */ 128,\n"
         "\t\t\t\t/* .maxMeshWorkGroupSizeZ_EXT = */ 128,\n"
         "\t\t\t\t/* .maxTaskWorkGroupSizeX_EXT = */ 128,\n"
         "\t\t\t\t/* .maxTaskWorkGroupSizeY_EXT = */ 128,\n"
         "\t\t\t\t/* .maxTaskWorkGroupSizeZ_EXT = */ 128,\n"
         "\t\t\t\t/* .maxMeshViewCountEXT = */ 4,")
  string(REPLACE "${vkfft_anchor}" "${vkfft_fields}" vkfft_fixed "${vkfft_text}")
  string(LENGTH "${vkfft_text}" before)
  string(LENGTH "${vkfft_fixed}" after)
  string(LENGTH "${vkfft_fields}" grown)
  string(LENGTH "${vkfft_anchor}" anchor)
  math(EXPR replaced "(${after} - ${before}) / (${grown} - ${anchor})")
  # Two initializers (the Vulkan and the OpenCL-to-SPIR-V paths); anything else is a header we do not know.
  if(NOT replaced EQUAL 2)
    message(FATAL_ERROR "${VKFFT_HEADER}: expected 2 glslang_resource_t initializers to fix, found ${replaced}")
  endif()
else()
  set(vkfft_fixed "${vkfft_text}")
endif()
set(VKFFT_FIXED_DIR ${CMAKE_BINARY_DIR}/vkfft)
# Written beside, then copied only when it differs, so a reconfigure does not rebuild its users.
file(WRITE ${VKFFT_FIXED_DIR}/vkFFT.h.new "${vkfft_fixed}")
configure_file(${VKFFT_FIXED_DIR}/vkFFT.h.new ${VKFFT_FIXED_DIR}/vkFFT.h COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VKFFT_HEADER} ${GLSLANG_C_INTERFACE})

add_library(stochspec_vkfft INTERFACE)
# SYSTEM: the header's own warnings are not ours (warnings are errors).
target_include_directories(stochspec_vkfft SYSTEM INTERFACE ${VKFFT_FIXED_DIR})
target_compile_definitions(stochspec_vkfft INTERFACE VKFFT_BACKEND=0)
target_link_libraries(stochspec_vkfft INTERFACE glslang::glslang glslang::SPIRV
                      glslang::glslang-default-resource-limits)
