#include "vk/context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "common/error.h"

namespace stochspec::vk {
namespace {

const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
const char* kNoDeviceHint =
    "no usable Vulkan device: install a driver (Debian: apt-get install mesa-vulkan-drivers for the lavapipe "
    "CPU device) or check `stochspec devices`";

const char* typeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

bool hasExtension(VkPhysicalDevice physical, const char* name) {
  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, extensions.data());
  for (const auto& e : extensions)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

int computeFamily(VkPhysicalDevice physical) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  for (uint32_t i = 0; i < count; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return int(i);
  return -1;
}

DeviceInfo describe(VkPhysicalDevice physical, int index) {
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
  vkGetPhysicalDeviceProperties2(physical, &props);
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(physical, &features);
  VkPhysicalDeviceShaderAtomicInt64Features atomics{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_INT64_FEATURES};
  VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &atomics};
  vkGetPhysicalDeviceFeatures2(physical, &features2);
  DeviceInfo info;
  info.index = index;
  info.name = props.properties.deviceName;
  info.type = typeName(props.properties.deviceType);
  info.driver = driver.driverName;
  info.driverInfo = driver.driverInfo;
  uint32_t api = props.properties.apiVersion;
  info.api = std::to_string(VK_API_VERSION_MAJOR(api)) + "." + std::to_string(VK_API_VERSION_MINOR(api)) + "." +
             std::to_string(VK_API_VERSION_PATCH(api));
  info.float64 = features.shaderFloat64;
  info.int64 = features.shaderInt64;
  info.int64Atomics = atomics.shaderBufferInt64Atomics;
  info.pushDescriptors = hasExtension(physical, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  info.computeQueue = computeFamily(physical) >= 0;
  return info;
}

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    static_cast<Context*>(user)->validationMessages++;
    std::fprintf(stderr, "stochspec: vulkan validation: %s\n", data->pMessage);
  }
  return VK_FALSE;
}

VkInstance createInstance(bool validation, Context* messengerOwner, VkDebugUtilsMessengerEXT* messenger,
                          const std::vector<const char*>& extra = {}) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "stochspec";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, extensions = extra;
  if (validation) {
    if (!hasLayer(kValidationLayer))
      throw Error(Exit::noDevice,
                  "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                  "(Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult result = vkCreateInstance(&info, nullptr, &instance);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER || result == VK_ERROR_INITIALIZATION_FAILED)
    throw Error(Exit::noDevice, kNoDeviceHint);
  check(result, "vkCreateInstance");
  if (validation) {
    VkDebugUtilsMessengerCreateInfoEXT m{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    m.pfnUserCallback = onValidationMessage;
    m.pUserData = messengerOwner;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    check(create(instance, &m, nullptr, messenger), "vkCreateDebugUtilsMessengerEXT");
  }
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  return devices;
}

// An explicit selector (index or case-sensitive name substring) wins; otherwise the first usable GPU,
// then any usable device (lavapipe).
int choose(const std::vector<DeviceInfo>& infos, const std::string& selector) {
  if (!selector.empty()) {
    char* end = nullptr;
    long index = std::strtol(selector.c_str(), &end, 10);
    for (const auto& d : infos)
      if ((*end == '\0' && d.index == index) || (*end != '\0' && d.name.find(selector) != std::string::npos)) {
        if (!d.usable())
          throw Error(Exit::noDevice, "device '" + d.name +
                                          "' lacks shaderInt64, VK_KHR_push_descriptor or a "
                                          "compute queue");
        return d.index;
      }
    throw Error(Exit::noDevice, "no Vulkan device matches --device '" + selector + "' (see `stochspec devices`)");
  }
  for (const auto& d : infos)
    if (d.usable() && d.type.ends_with("gpu")) return d.index;
  for (const auto& d : infos)
    if (d.usable()) return d.index;
  throw Error(Exit::noDevice, kNoDeviceHint);
}

bool validationFromEnvironment() {
  const char* v = std::getenv("STOCHSPEC_VALIDATION");
  return v && std::strcmp(v, "0") != 0 && *v != '\0';
}

}  // namespace

const char* resultName(VkResult result) {
  switch (result) {
    case VK_SUCCESS:
      return "VK_SUCCESS";
    case VK_NOT_READY:
      return "VK_NOT_READY";
    case VK_TIMEOUT:
      return "VK_TIMEOUT";
    case VK_INCOMPLETE:
      return "VK_INCOMPLETE";
    case VK_SUBOPTIMAL_KHR:
      return "VK_SUBOPTIMAL_KHR";
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED:
      return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST:
      return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_MEMORY_MAP_FAILED:
      return "VK_ERROR_MEMORY_MAP_FAILED";
    case VK_ERROR_LAYER_NOT_PRESENT:
      return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT:
      return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT:
      return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      return "VK_ERROR_INCOMPATIBLE_DRIVER";
    case VK_ERROR_TOO_MANY_OBJECTS:
      return "VK_ERROR_TOO_MANY_OBJECTS";
    case VK_ERROR_SURFACE_LOST_KHR:
      return "VK_ERROR_SURFACE_LOST_KHR";
    case VK_ERROR_OUT_OF_DATE_KHR:
      return "VK_ERROR_OUT_OF_DATE_KHR";
    default:
      return "VkResult";
  }
}

void check(VkResult result, const char* what) {
  if (result == VK_SUCCESS) return;
  const std::string failed =
      std::string(what) + " failed (" + resultName(result) + " " + std::to_string(int(result)) + ")";
  // Running out of memory is the user's size, not a broken driver: its own code, and what to do.
  if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw Error(Exit::outOfMemory, failed + ": out of memory; use a smaller K, N or batch, or a device with more");
  throw Error(Exit::noDevice, failed);
}

std::vector<DeviceInfo> listDevices() {
  VkInstance instance = createInstance(false, nullptr, nullptr);
  std::vector<DeviceInfo> infos;
  int index = 0;
  for (VkPhysicalDevice p : physicalDevices(instance)) infos.push_back(describe(p, index++));
  vkDestroyInstance(instance, nullptr);
  return infos;
}

void createContext(Context& ctx, const ContextOptions& options) {
  ctx.instance = createInstance(options.validation || validationFromEnvironment(), &ctx, &ctx.messenger,
                                options.instanceExtensions);
  std::vector<VkPhysicalDevice> devices = physicalDevices(ctx.instance);
  std::vector<DeviceInfo> infos;
  for (size_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], int(i)));
  int chosen = 0;
  try {
    chosen = choose(infos, options.device);
  } catch (...) {
    destroyContext(ctx);
    throw;
  }
  ctx.physical = devices[size_t(chosen)];
  ctx.info = infos[size_t(chosen)];
  vkGetPhysicalDeviceProperties(ctx.physical, &ctx.properties);
  vkGetPhysicalDeviceMemoryProperties(ctx.physical, &ctx.memory);
  ctx.queueFamily = uint32_t(computeFamily(ctx.physical));

  uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical, &familyCount, families.data());
  ctx.timestamps = families[ctx.queueFamily].timestampValidBits > 0;

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = ctx.queueFamily;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkPhysicalDeviceFeatures features{};
  features.shaderInt64 = VK_TRUE;
  features.shaderFloat64 = ctx.info.float64 ? VK_TRUE : VK_FALSE;
  std::vector<const char*> extensions = options.deviceExtensions;
  extensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  info.pEnabledFeatures = &features;
  // The NUFFT's spreading adds int64 fixed point with atomics (host/spectrum/nufft_gpu.cpp), where offered.
  VkPhysicalDeviceShaderAtomicInt64Features atomics{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_INT64_FEATURES};
  atomics.shaderBufferInt64Atomics = ctx.info.int64Atomics ? VK_TRUE : VK_FALSE;
  info.pNext = &atomics;
  check(vkCreateDevice(ctx.physical, &info, nullptr, &ctx.device), "vkCreateDevice");
  vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
  ctx.cmdPushDescriptorSet =
      reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(ctx.device, "vkCmdPushDescriptorSetKHR"));

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = ctx.queueFamily;
  check(vkCreateCommandPool(ctx.device, &pool, nullptr, &ctx.commandPool), "vkCreateCommandPool");
}

void destroyContext(Context& ctx) {
  if (ctx.device) {
    vkDeviceWaitIdle(ctx.device);
    vkDestroyCommandPool(ctx.device, ctx.commandPool, nullptr);
    vkDestroyDevice(ctx.device, nullptr);
  }
  if (ctx.messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx.instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(ctx.instance, ctx.messenger, nullptr);
  }
  if (ctx.instance) vkDestroyInstance(ctx.instance, nullptr);
  ctx.device = VK_NULL_HANDLE;
  ctx.messenger = VK_NULL_HANDLE;
  ctx.instance = VK_NULL_HANDLE;
}

void submitAndWait(Context& ctx, const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.commandPool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd), "vkAllocateCommandBuffers");
  auto release = std::unique_ptr<VkCommandBuffer_T, std::function<void(VkCommandBuffer)>>(
      cmd, [&ctx](VkCommandBuffer c) { vkFreeCommandBuffers(ctx.device, ctx.commandPool, 1, &c); });

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  record(cmd);
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(ctx.device, &fenceInfo, nullptr, &fence), "vkCreateFence");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VkResult result = vkQueueSubmit(ctx.queue, 1, &submit, fence);
  if (result == VK_SUCCESS) result = vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(ctx.device, fence, nullptr);
  check(result, "vkQueueSubmit");
}

}  // namespace stochspec::vk
