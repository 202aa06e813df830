// A 2-D device image with its memory and one view: render targets, resolve targets,
// shadow maps and textures. Layout transitions are recorded by the caller (barrier()).
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "vk/context.h"

namespace speechface::vk {

class Image {
 public:
  Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
  // An array of `layers` images with `mip_levels` levels each, one 2-D array view (textures).
  Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
        uint32_t layers, uint32_t mip_levels);
  ~Image();
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkFormat format() const { return format_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  uint32_t layers() const { return layers_; }
  uint32_t mip_levels() const { return mip_levels_; }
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
  uint32_t width_ = 0, height_ = 0, layers_ = 1, mip_levels_ = 1;
  void create(const Context& ctx, VkImageUsageFlags usage, VkSampleCountFlagBits samples, VkImageViewType view_type);
};

// RGBA8 texels of every layer's every mip level (levels[layer][mip], mip m of size
// max(1, width >> m) x max(1, height >> m)) copied into `image` through a staging buffer;
// the image is left in SHADER_READ_ONLY_OPTIMAL. Throws Error when the sizes disagree.
void upload_texels(const Context& ctx, const Image& image, const std::vector<std::vector<std::vector<uint8_t>>>& levels);

}  // namespace speechface::vk
