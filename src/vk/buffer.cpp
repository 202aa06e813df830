#include "vk/buffer.h"

#include <string>
#include <utility>

namespace speechface::vk {

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage)
    : device_(ctx.device()), size_(size) {
  if (size == 0) throw Error("Vulkan: a buffer of zero bytes was requested");
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(device_, &info, nullptr, &buffer_), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, buffer_, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  try {
    alloc.memoryTypeIndex = ctx.find_memory_type(
        req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkAllocateMemory(device_, &alloc, nullptr, &memory_), "vkAllocateMemory");
    check(vkBindBufferMemory(device_, buffer_, memory_, 0), "vkBindBufferMemory");
    check(vkMapMemory(device_, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
  } catch (...) {
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
    vkDestroyBuffer(device_, buffer_, nullptr);
    throw;
  }
}

Buffer::Buffer(Buffer&& other) noexcept
    : device_(other.device_),
      buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)),
      memory_(std::exchange(other.memory_, VK_NULL_HANDLE)),
      size_(other.size_),
      mapped_(std::exchange(other.mapped_, nullptr)) {}

Buffer::~Buffer() {
  if (memory_) vkFreeMemory(device_, memory_, nullptr);  // unmaps implicitly
  if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
}

namespace {
VkDeviceSize texel_bytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SFLOAT: return 4;
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: throw Error("internal: vk::TexelView knows no texel size for format " + std::to_string(format));
  }
}
}  // namespace

TexelView::TexelView(const Context& ctx, const Buffer& buffer, VkFormat format) : device_(ctx.device()) {
  // A device reads at most maxTexelBufferElements texels through one view (Vulkan asks only
  // 65536 of it; lavapipe gives 2^27): past it the view would read garbage, so say so.
  const VkDeviceSize texels = buffer.size() / texel_bytes(format);
  if (texels > ctx.limits().maxTexelBufferElements)
    throw Error("Vulkan: " + std::to_string(texels) + " texels in one buffer, more than this device's " +
                std::to_string(ctx.limits().maxTexelBufferElements) + " (lower the subdivision level)");
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer.handle();
  info.format = format;
  info.offset = 0;
  info.range = VK_WHOLE_SIZE;
  check(vkCreateBufferView(device_, &info, nullptr, &view_), "vkCreateBufferView");
}

TexelView::~TexelView() {
  if (view_) vkDestroyBufferView(device_, view_, nullptr);
}

}  // namespace speechface::vk
