// A storage buffer in host-visible, coherent memory: the CPU writes inputs and reads
// results through a persistent mapping. (On lavapipe all memory is host memory, so a
// staging copy would only cost time; a discrete-GPU path can add device-local buffers.)
#pragma once
#include <vulkan/vulkan.h>

#include <cstring>
#include <span>

#include "vk/context.h"

namespace speechface::vk {

class Buffer {
 public:
  Buffer(const Context& ctx, VkDeviceSize size,
         VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&&) = delete;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* data() const { return mapped_; }

  template <class T>
  std::span<T> as() const { return {static_cast<T*>(mapped_), static_cast<size_t>(size_ / sizeof(T))}; }

  template <class T>
  void upload(std::span<const T> values) const {
    if (values.size_bytes() > size_) throw Error("Vulkan: upload larger than its buffer");
    std::memcpy(mapped_, values.data(), values.size_bytes());
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

// A view of a buffer as an array of `format` texels, read in shaders as a samplerBuffer
// (texelFetch). The buffer needs UNIFORM_TEXEL_BUFFER usage and outlives the view. On
// lavapipe a texelFetch of a vec4 texel gathers all eight lanes' texels at once, where a
// storage buffer's vec4 with a per-lane index is four scalar loads per lane, each a branch
// on its lane's mask (docs/benchmarks.md): the shading pass reads its per-triangle and
// per-vertex data this way.
class TexelView {
 public:
  TexelView(const Context& ctx, const Buffer& buffer, VkFormat format);
  ~TexelView();
  TexelView(const TexelView&) = delete;
  TexelView& operator=(const TexelView&) = delete;

  VkBufferView handle() const { return view_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkBufferView view_ = VK_NULL_HANDLE;
};

}  // namespace speechface::vk
