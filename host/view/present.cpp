#include "view/present.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "common/error.h"

namespace stochspec::view {
namespace {

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags srcAccess,
                  VkAccessFlags dstAccess, VkPipelineStageFlags srcStage, VkPipelineStageFlags dstStage) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = srcAccess;
  b.dstAccessMask = dstAccess;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

void destroySwapchain(vk::Context& ctx, Window& w) {
  for (VkSemaphore s : w.rendered) vkDestroySemaphore(ctx.device, s, nullptr);
  w.rendered.clear();
  w.images.clear();
  if (w.swapchain) vkDestroySwapchainKHR(ctx.device, w.swapchain, nullptr);
  w.swapchain = VK_NULL_HANDLE;
}

}  // namespace

void createWindow(vk::Context& ctx, Window& w, int width, int height, const char* title) {
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  w.glfw = glfwCreateWindow(width, height, title, nullptr, nullptr);
  if (!w.glfw) throw Error(Exit::noDevice, "cannot open a window on display " + std::string(std::getenv("DISPLAY")));
  vk::check(glfwCreateWindowSurface(ctx.instance, w.glfw, nullptr, &w.surface), "glfwCreateWindowSurface");
  VkBool32 supported = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical, ctx.queueFamily, w.surface, &supported);
  if (!supported)
    throw Error(Exit::noDevice, "the compute queue of " + ctx.info.name + " cannot present to the window");
  VkSemaphoreCreateInfo s{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  vk::check(vkCreateSemaphore(ctx.device, &s, nullptr, &w.acquired), "vkCreateSemaphore");
  VkFenceCreateInfo f{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(ctx.device, &f, nullptr, &w.frameDone), "vkCreateFence");
}

void destroyWindow(vk::Context& ctx, Window& w) {
  if (ctx.device) vkDeviceWaitIdle(ctx.device);
  destroySwapchain(ctx, w);
  if (w.acquired) vkDestroySemaphore(ctx.device, w.acquired, nullptr);
  if (w.frameDone) vkDestroyFence(ctx.device, w.frameDone, nullptr);
  if (w.surface) vkDestroySurfaceKHR(ctx.instance, w.surface, nullptr);
  if (w.glfw) glfwDestroyWindow(w.glfw);
  w = Window{};
}

bool recreateSwapchain(vk::Context& ctx, Window& w) {
  vkDeviceWaitIdle(ctx.device);
  w.resized = false;
  VkSurfaceCapabilitiesKHR caps{};
  vk::check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physical, w.surface, &caps),
            "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(w.glfw, &fw, &fh);
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == UINT32_MAX)
    extent = {std::clamp(std::uint32_t(fw), caps.minImageExtent.width, caps.maxImageExtent.width),
              std::clamp(std::uint32_t(fh), caps.minImageExtent.height, caps.maxImageExtent.height)};
  if (extent.width == 0 || extent.height == 0 || fw == 0 || fh == 0) {
    destroySwapchain(ctx, w);
    return false;
  }
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    throw Error(Exit::noDevice, "the window's swapchain images cannot be copied to and from");

  std::uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, w.surface, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, w.surface, &count, formats.data());
  // UNORM: the bytes the display shader writes are the bytes shown (and read back by screenshots).
  auto chosen = std::find_if(formats.begin(), formats.end(), [](const VkSurfaceFormatKHR& f) {
    return f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM;
  });
  if (chosen == formats.end()) throw Error(Exit::noDevice, "the window offers no 8-bit UNORM RGBA format");

  vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, w.surface, &count, nullptr);
  std::vector<VkPresentModeKHR> modes(count);
  vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, w.surface, &count, modes.data());
  // Accumulation paces the frames, not the display's refresh.
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
  for (VkPresentModeKHR m : {VK_PRESENT_MODE_IMMEDIATE_KHR, VK_PRESENT_MODE_MAILBOX_KHR})
    if (std::find(modes.begin(), modes.end(), m) != modes.end()) mode = m;

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = w.surface;
  info.minImageCount =
      caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
  info.imageFormat = chosen->format;
  info.imageColorSpace = chosen->colorSpace;
  info.imageExtent = extent;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  if (!(caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR))
    info.compositeAlpha = VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  info.presentMode = mode;
  info.clipped = VK_TRUE;
  info.oldSwapchain = w.swapchain;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  vk::check(vkCreateSwapchainKHR(ctx.device, &info, nullptr, &created), "vkCreateSwapchainKHR");
  destroySwapchain(ctx, w);
  w.swapchain = created;
  w.bgra = chosen->format == VK_FORMAT_B8G8R8A8_UNORM;
  w.extent = extent;
  vkGetSwapchainImagesKHR(ctx.device, w.swapchain, &count, nullptr);
  w.images.resize(count);
  vkGetSwapchainImagesKHR(ctx.device, w.swapchain, &count, w.images.data());
  VkSemaphoreCreateInfo s{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  w.rendered.resize(count);
  for (VkSemaphore& sem : w.rendered) vk::check(vkCreateSemaphore(ctx.device, &s, nullptr, &sem), "vkCreateSemaphore");
  return true;
}

bool present(vk::Context& ctx, Window& w, const vk::Buffer& pixels, const vk::Buffer* screenshot,
             const std::function<void(VkCommandBuffer)>& record) {
  std::uint32_t index = 0;
  VkResult acquired = vkAcquireNextImageKHR(ctx.device, w.swapchain, UINT64_MAX, w.acquired, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    recreateSwapchain(ctx, w);
    return false;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) vk::check(acquired, "vkAcquireNextImageKHR");

  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.commandPool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  vk::check(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  record(cmd);
  vk::computeBarrier(cmd);
  VkImage image = w.images[index];
  imageBarrier(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
               VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {w.extent.width, w.extent.height, 1};
  vkCmdCopyBufferToImage(cmd, pixels.buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  if (screenshot) {
    imageBarrier(cmd, image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    vkCmdCopyImageToBuffer(cmd, image, layout, screenshot->buffer, 1, &copy);
    vk::computeBarrier(cmd);
  }
  imageBarrier(cmd, image, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_ACCESS_TRANSFER_WRITE_BIT, 0,
               VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
  vk::check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  const VkPipelineStageFlags wait = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &w.acquired;
  submit.pWaitDstStageMask = &wait;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &w.rendered[index];
  vk::check(vkResetFences(ctx.device, 1, &w.frameDone), "vkResetFences");
  VkResult result = vkQueueSubmit(ctx.queue, 1, &submit, w.frameDone);
  VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  info.waitSemaphoreCount = 1;
  info.pWaitSemaphores = &w.rendered[index];
  info.swapchainCount = 1;
  info.pSwapchains = &w.swapchain;
  info.pImageIndices = &index;
  VkResult presented = result == VK_SUCCESS ? vkQueuePresentKHR(ctx.queue, &info) : result;
  // One frame in flight: the next frame reuses the acquire semaphore and the screenshot buffer.
  if (result == VK_SUCCESS) vkWaitForFences(ctx.device, 1, &w.frameDone, VK_TRUE, UINT64_MAX);
  vkFreeCommandBuffers(ctx.device, ctx.commandPool, 1, &cmd);
  vk::check(result, "vkQueueSubmit");
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR || w.resized)
    recreateSwapchain(ctx, w);
  else
    vk::check(presented, "vkQueuePresentKHR");
  return true;
}

}  // namespace stochspec::view
