// The viewer's window: a GLFW window without a client API, its Vulkan surface and a swapchain whose images are
// filled by a buffer copy (the display shader writes packed pixels; no render pass needed).
#pragma once

// vulkan.h first: glfw3.h declares glfwCreateWindowSurface only when it sees Vulkan.
#include <vulkan/vulkan.h>
// clang-format off
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
// clang-format on

#include <cstdint>
#include <functional>
#include <vector>

#include "vk/buffer.h"
#include "vk/context.h"

namespace stochspec::view {

struct Window {
  GLFWwindow* glfw = nullptr;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  bool bgra = false;  // the format stores B, G, R, A
  VkExtent2D extent{};
  std::vector<VkImage> images;
  std::vector<VkSemaphore> rendered;  // per image: the copy finished, presentation may start
  VkSemaphore acquired = VK_NULL_HANDLE;
  VkFence frameDone = VK_NULL_HANDLE;
  bool resized = false;  // set by the owner's framebuffer-size callback
};

// Throws Error(Exit::noDevice) naming what is missing: the display (DISPLAY unset or unreachable), GLFW's Vulkan
// support, or a queue that can present. Call glfwInit first; `ctx` must have been created with
// glfwGetRequiredInstanceExtensions and VK_KHR_swapchain.
void createWindow(vk::Context& ctx, Window& w, int width, int height, const char* title);
void destroyWindow(vk::Context& ctx, Window& w);

// (Re)creates the swapchain at the framebuffer's size; false while the window is minimised (size 0).
bool recreateSwapchain(vk::Context& ctx, Window& w);

// Copies `pixels` (extent-sized, packed 8-bit in the swapchain's order) into the next image and presents it,
// after `record` has recorded what writes them. With `screenshot` (host-visible, same size) the image is also
// copied back before presentation. Recreates the swapchain when it is out of date; false when nothing was shown.
bool present(vk::Context& ctx, Window& w, const vk::Buffer& pixels, const vk::Buffer* screenshot,
             const std::function<void(VkCommandBuffer)>& record);

}  // namespace stochspec::view
