#include "vk/buffer.h"

#include <string>

#include "common/error.h"

namespace stochspec::vk {
namespace {

uint32_t findMemoryType(const Context& ctx, uint32_t allowed, VkMemoryPropertyFlags required,
                        VkMemoryPropertyFlags preferred) {
  for (VkMemoryPropertyFlags want : {required | preferred, required})
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
      if ((allowed & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
  throw Error(Exit::noDevice, "no suitable Vulkan memory type");
}

}  // namespace

Buffer createBuffer(Context& ctx, VkDeviceSize size, Memory memory) {
  if (size > ctx.properties.limits.maxStorageBufferRange)
    throw Error(Exit::usage, "a buffer of " + std::to_string(size) +
                                 " bytes exceeds the device's storage buffer "
                                 "range (" +
                                 std::to_string(ctx.properties.limits.maxStorageBufferRange) + " bytes)");
  Buffer b;
  b.size = size;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT |
               VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(ctx.device, &info, nullptr, &b.buffer), "vkCreateBuffer");

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex =
      memory == Memory::host
          ? findMemoryType(ctx, req.memoryTypeBits,
                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                           VK_MEMORY_PROPERTY_HOST_CACHED_BIT)
          : findMemoryType(ctx, req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  // A failed allocation, bind or map leaves nothing behind.
  auto checkOrFree = [&](VkResult result, const char* call) {
    if (result == VK_SUCCESS) return;
    destroyBuffer(ctx, b);
    check(result, call);
  };
  checkOrFree(vkAllocateMemory(ctx.device, &alloc, nullptr, &b.memory), "vkAllocateMemory");
  checkOrFree(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0), "vkBindBufferMemory");
  if (memory == Memory::host) checkOrFree(vkMapMemory(ctx.device, b.memory, 0, size, 0, &b.mapped), "vkMapMemory");
  return b;
}

void destroyBuffer(Context& ctx, Buffer& b) {
  if (b.texel) vkDestroyBufferView(ctx.device, b.texel, nullptr);
  if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
  if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
  b = Buffer{};
}

void createTexelView(Context& ctx, Buffer& b) {
  VkFormatProperties format;
  vkGetPhysicalDeviceFormatProperties(ctx.physical, VK_FORMAT_R32G32B32A32_UINT, &format);
  if (!(format.bufferFeatures & VK_FORMAT_FEATURE_STORAGE_TEXEL_BUFFER_BIT))
    throw Error(Exit::noDevice, "device lacks rgba32ui storage texel buffers");
  if (b.size / 16 > ctx.properties.limits.maxTexelBufferElements)
    throw Error(Exit::usage, "a texel buffer of " + std::to_string(b.size / 16) +
                                 " texels exceeds the device's limit (" +
                                 std::to_string(ctx.properties.limits.maxTexelBufferElements) + ")");
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = b.buffer;
  info.format = VK_FORMAT_R32G32B32A32_UINT;
  info.range = b.size / 16 * 16;
  check(vkCreateBufferView(ctx.device, &info, nullptr, &b.texel), "vkCreateBufferView");
}

void computeBarrier(VkCommandBuffer cmd) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                          VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(
      cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
      &barrier, 0, nullptr, 0, nullptr);
}

}  // namespace stochspec::vk
