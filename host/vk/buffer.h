// Storage buffers. Host-visible buffers are persistently mapped; device buffers are reached through copies.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>

#include "vk/context.h"

namespace stochspec::vk {

enum class Memory { device, host };  // host: HOST_VISIBLE | HOST_COHERENT, cached where offered (readback)

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;               // only for Memory::host
  VkBufferView texel = VK_NULL_HANDLE;  // rgba32ui storage texel view, from createTexelView
};

// Throws Error(Exit::usage) when `size` exceeds the device's storage-buffer range.
Buffer createBuffer(Context& ctx, VkDeviceSize size, Memory memory);
void destroyBuffer(Context& ctx, Buffer& buffer);  // and its texel view

// Gives `buffer` a view as a storage texel buffer of rgba32ui texels (16 bytes each), for shaders that read it
// as a uimageBuffer: lavapipe loads texels for all SIMD invocations at once, where it loads storage buffers one
// invocation at a time (docs/performance.md). Throws Error(Exit::noDevice) when the device cannot.
void createTexelView(Context& ctx, Buffer& buffer);

// Makes compute and transfer writes visible to later compute, transfer and host reads (also across
// submissions: record it last in a command buffer whose results are read afterwards).
void computeBarrier(VkCommandBuffer cmd);

}  // namespace stochspec::vk
