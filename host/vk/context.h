// Vulkan: one instance, one physical device, one compute queue. Headless unless the caller (the viewer) asks for
// the surface and swapchain extensions.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace stochspec::vk {

struct DeviceInfo {
  int index = 0;
  std::string name, type, driver, driverInfo, api;
  bool float64 = false, int64 = false, pushDescriptors = false, computeQueue = false;
  bool int64Atomics = false;  // shaderBufferInt64Atomics: the NUFFT path needs it
  bool usable() const { return int64 && pushDescriptors && computeQueue; }
};

struct ContextOptions {
  std::string device;       // "" = automatic (a GPU if present, else lavapipe); an index or a name substring
  bool validation = false;  // enable VK_LAYER_KHRONOS_validation (also STOCHSPEC_VALIDATION=1)
  std::vector<const char*> instanceExtensions, deviceExtensions;  // beyond those every verb needs
};

struct Context {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queueFamily = 0;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  DeviceInfo info;
  bool timestamps = false;
  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;
  std::atomic<int> validationMessages{0};  // warnings and errors reported by the validation layer
};

// Devices the loader sees (an instance is created and destroyed for the query).
std::vector<DeviceInfo> listDevices();

// Throws Error(Exit::noDevice) with the package to install when no usable device exists.
void createContext(Context& ctx, const ContextOptions& options);
void destroyContext(Context& ctx);

// Records commands into a one-time command buffer, submits them and waits.
void submitAndWait(Context& ctx, const std::function<void(VkCommandBuffer)>& record);

// Throws Error(Exit::noDevice) naming the call when result is not VK_SUCCESS.
// Throws unless VK_SUCCESS, naming `what` (the failing call) and the result: Exit::outOfMemory for the two
// out-of-memory results, Exit::noDevice for the rest.
void check(VkResult result, const char* what);
const char* resultName(VkResult result);

}  // namespace stochspec::vk
