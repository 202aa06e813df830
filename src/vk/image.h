// A 2-D device image with its memory and one view: render targets, resolve targets,
// shadow maps and textures. Layout transitions are recorded by the caller (barrier()).
#pragma once
#include <vulkan/vulkan.h>

#include "vk/context.h"

namespace speechface::vk {

class Image {
 public:
  Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
  ~Image();
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkFormat format() const { return format_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  VkImageAspectFlags aspect() const { return aspect_; }

  // Records a full-image layout transition with a conservative (all-commands) barrier.
  void transition(VkCommandBuffer cmd, VkImageLayout from, VkImageLayout to) const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkImageAspectFlags aspect_ = VK_IMAGE_ASPECT_COLOR_BIT;
  uint32_t width_ = 0, height_ = 0;
};

}  // namespace speechface::vk
