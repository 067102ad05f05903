// A compute program: an embedded SPIR-V module, its bindings (push descriptors: storage buffers, or storage texel
// buffers through Buffer::texel), a push-constant block and specialization constants fixed at creation.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "vk/buffer.h"

namespace stochspec::vk {

struct Program {
  VkShaderModule module = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  std::vector<VkDescriptorType> types;  // per binding
  uint32_t pushSize = 0;
};

// specialization: values for constant_id 0, 1, … (uint32 each).
Program createProgram(Context& ctx, std::string_view shader, uint32_t bindings, uint32_t pushSize,
                      const std::vector<uint32_t>& specialization);
// Bindings of the given types: VK_DESCRIPTOR_TYPE_STORAGE_BUFFER or VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER.
Program createProgram(Context& ctx, std::string_view shader, const std::vector<VkDescriptorType>& types,
                      uint32_t pushSize, const std::vector<uint32_t>& specialization);
void destroyProgram(Context& ctx, Program& program);

// Binds the program, pushes `buffers` to bindings 0…, pushes the constants and dispatches.
void dispatch(Context& ctx, VkCommandBuffer cmd, const Program& program, std::initializer_list<const Buffer*> buffers,
              const void* push, uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1);

}  // namespace stochspec::vk
