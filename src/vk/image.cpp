#include "vk/image.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "vk/buffer.h"

namespace speechface::vk {

Image::Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
             VkSampleCountFlagBits samples)
    : device_(ctx.device()), format_(format), width_(width), height_(height) {
  create(ctx, usage, samples, VK_IMAGE_VIEW_TYPE_2D);
}

Image::Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
             uint32_t layers, uint32_t mip_levels)
    : device_(ctx.device()), format_(format), width_(width), height_(height), layers_(layers), mip_levels_(mip_levels) {
  create(ctx, usage, VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
}

void Image::create(const Context& ctx, VkImageUsageFlags usage, VkSampleCountFlagBits samples, VkImageViewType view_type) {
  aspect_ = format_ == VK_FORMAT_D32_SFLOAT ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format_;
  info.extent = {width_, height_, 1};
  info.mipLevels = mip_levels_;
  info.arrayLayers = layers_;
  info.samples = samples;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  check(vkCreateImage(device_, &info, nullptr, &image_), "vkCreateImage");
  try {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device_, image_, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = ctx.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check(vkAllocateMemory(device_, &alloc, nullptr, &memory_), "vkAllocateMemory (image)");
    check(vkBindImageMemory(device_, image_, memory_, 0), "vkBindImageMemory");
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image_;
    view.viewType = view_type;
    view.format = format_;
    view.subresourceRange = {aspect_, 0, mip_levels_, 0, layers_};
    check(vkCreateImageView(device_, &view, nullptr, &view_), "vkCreateImageView");
  } catch (...) {
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
    vkDestroyImage(device_, image_, nullptr);
    image_ = VK_NULL_HANDLE, memory_ = VK_NULL_HANDLE;
    throw;
  }
}

Image::~Image() {
  if (view_) vkDestroyImageView(device_, view_, nullptr);
  if (image_) vkDestroyImage(device_, image_, nullptr);
  if (memory_) vkFreeMemory(device_, memory_, nullptr);
}

void Image::transition(VkCommandBuffer cmd, VkImageLayout from, VkImageLayout to) const {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image_;
  b.subresourceRange = {aspect_, 0, mip_levels_, 0, layers_};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 0, nullptr,
                       0, nullptr, 1, &b);
}

void upload_texels(const Context& ctx, const Image& image, const std::vector<std::vector<std::vector<uint8_t>>>& levels) {
  if (levels.size() != image.layers()) throw Error("texture upload: one list of mip levels per layer");
  VkDeviceSize bytes = 0;
  for (const auto& layer : levels) {
    if (layer.size() != image.mip_levels()) throw Error("texture upload: every layer needs every mip level");
    for (uint32_t m = 0; m < image.mip_levels(); ++m) {
      const VkDeviceSize w = std::max(1u, image.width() >> m), h = std::max(1u, image.height() >> m);
      if (layer[m].size() != 4 * w * h) throw Error("texture upload: a mip level of the wrong size");
      bytes += layer[m].size();
    }
  }
  Buffer staging(ctx, std::max<VkDeviceSize>(bytes, 16), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::vector<VkBufferImageCopy> copies;
  VkDeviceSize offset = 0;
  for (uint32_t l = 0; l < image.layers(); ++l)
    for (uint32_t m = 0; m < image.mip_levels(); ++m) {
      std::memcpy(static_cast<uint8_t*>(staging.data()) + offset, levels[l][m].data(), levels[l][m].size());
      VkBufferImageCopy c{};
      c.bufferOffset = offset;
      c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, l, 1};
      c.imageExtent = {std::max(1u, image.width() >> m), std::max(1u, image.height() >> m), 1};
      copies.push_back(c);
      offset += levels[l][m].size();
    }
  ctx.run_commands([&](VkCommandBuffer cmd) {
    image.transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           static_cast<uint32_t>(copies.size()), copies.data());
    image.transition(cmd, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
}

}  // namespace speechface::vk
