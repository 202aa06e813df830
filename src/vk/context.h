// Headless Vulkan: one instance, one physical device, one queue family that does
// compute + graphics, a command pool. Every step of set-up reports a readable error.
#pragma once
#include <vulkan/vulkan.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"

namespace speechface::vk {

// Throws Error("<what>: <VkResult name>") unless result is VK_SUCCESS.
void check(VkResult result, const char* what);

// Destroys what every pipeline owns (compute.h, graphics.h), each handle only if set, and
// clears them: the one teardown for both kinds, safe to call twice.
void destroy_pipeline_objects(VkDevice device, VkDescriptorPool& pool, VkPipeline& pipeline, VkPipelineLayout& layout,
                              VkDescriptorSetLayout& set_layout) noexcept;
const char* result_name(VkResult result);

struct DeviceInfo {
  std::string name;         // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string driver_name;  // e.g. "llvmpipe"
  std::string driver_info;  // e.g. "Mesa 22.3.6 (LLVM 15.0.6)"
  std::string type;         // "discrete", "integrated", "cpu", ...
  uint32_t api_version = 0;
  uint32_t vendor_id = 0;
  std::string api_version_string() const;
};

// Lists the devices a Context could pick; throws Error when Vulkan has none.
std::vector<DeviceInfo> list_devices();

class Context {
 public:
  // Picks SPEECHFACE_VK_DEVICE (a substring of the device name) when set, otherwise
  // the first discrete, then integrated, then any device. Throws Error naming the
  // step that failed, e.g. when no Vulkan driver is installed.
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceLimits& limits() const { return limits_; }

  // Index of a memory type allowed by `type_bits` with all of `flags`; throws if none.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const;

  // Records commands with `record` into a fresh command buffer, submits and waits.
  void run_commands(const std::function<void(VkCommandBuffer)>& record) const;

  // SPEECHFACE_VK_VALIDATION=1: the Khronos validation layer is on and every warning or
  // error it reports is printed to stderr ("vulkan validation: ...") and counted here.
  bool validation() const { return messenger_ != VK_NULL_HANDLE; }
  int validation_messages() const { return validation_messages_; }

 private:
  void destroy_messenger();
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  int validation_messages_ = 0;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  DeviceInfo info_;
  VkPhysicalDeviceLimits limits_{};
  VkPhysicalDeviceMemoryProperties memory_{};
};

}  // namespace speechface::vk
