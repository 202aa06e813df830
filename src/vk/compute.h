// A compute pipeline over N buffers (bindings 0..N-1 of set 0: storage buffers, or uniform
// buffers where a bit of `uniform_buffers` says so), M combined image samplers after them
// (bindings N..N+M-1), T uniform texel buffers after those (N+M..N+M+T-1) and a
// push-constant block: the shape of every compute pass the renderer runs.
#pragma once
#include <vulkan/vulkan.h>

#include <span>
#include <string>
#include <vector>

#include "vk/buffer.h"

namespace speechface::vk {

// An image view read through a sampler, in SHADER_READ_ONLY_OPTIMAL layout.
struct SampledImage {
  VkImageView view = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
};

class ComputePipeline {
 public:
  // `shader` names an embedded shader (e.g. "scale_buffer.comp"). `specialization[i]` is
  // the value of the shader's `constant_id = i`: settings fixed for the pipeline's life,
  // which the driver folds away (lavapipe runs both sides of every runtime branch).
  // `uniform_buffers`: bit i makes buffer binding i a uniform buffer (buffer_descriptor_type says why).
  ComputePipeline(const Context& ctx, const std::string& shader, uint32_t buffer_count,
                  uint32_t push_constant_bytes, uint32_t sampler_count = 0,
                  std::span<const int32_t> specialization = {}, uint32_t texel_buffer_count = 0,
                  uint32_t uniform_buffers = 0);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  // Binds `buffers` (in binding order), pushes `constants` and dispatches `groups_x` groups.
  // Descriptor sets come from a per-pipeline pool, allocated once per distinct binding.
  void dispatch(VkCommandBuffer cmd, std::span<const Buffer* const> buffers,
                const void* constants, uint32_t groups_x, uint32_t groups_y = 1,
                std::span<const SampledImage> images = {}, std::span<const VkBufferView> texels = {});
  // The same, with the group counts read on the device from `args` at `offset` (a
  // VkDispatchIndirectCommand a previous pass wrote; the buffer needs INDIRECT usage).
  void dispatch_indirect(VkCommandBuffer cmd, std::span<const Buffer* const> buffers, const void* constants,
                         const Buffer& args, VkDeviceSize offset, std::span<const SampledImage> images = {},
                         std::span<const VkBufferView> texels = {});

 private:
  void bind(VkCommandBuffer cmd, std::span<const Buffer* const> buffers, const void* constants,
            std::span<const SampledImage> images, std::span<const VkBufferView> texels);
  void release() noexcept;
  VkDescriptorType descriptor_type(uint32_t binding) const;
  VkDescriptorSet descriptor_set_for(std::span<const Buffer* const> buffers, std::span<const SampledImage> images,
                                     std::span<const VkBufferView> texels);

  VkDevice device_ = VK_NULL_HANDLE;
  uint32_t buffer_count_ = 0;
  uint32_t sampler_count_ = 0;
  uint32_t texel_buffer_count_ = 0;
  uint32_t uniform_buffers_ = 0;
  uint32_t push_constant_bytes_ = 0;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  // Descriptor sets by the handles they bind (buffers, then image views and samplers, then texel views).
  std::vector<std::pair<std::vector<uint64_t>, VkDescriptorSet>> sets_;
};

// The descriptor type of buffer binding `binding` under a `uniform_buffers` mask. Data every
// invocation reads alike (a frame's matrices, lights, materials) belongs in a uniform
// buffer: lavapipe (Mesa 22) reads a storage buffer one invocation at a time, a branch per
// lane and component even where the address is the same for all, and a uniform buffer at a
// constant offset with one load for the whole SIMD vector (a gather where it varies).
VkDescriptorType buffer_descriptor_type(uint32_t uniform_buffers, uint32_t binding);

// Makes one compute pass's writes visible to the next pass and to the host.
void compute_to_compute_barrier(VkCommandBuffer cmd);

// Vulkan shader module from an embedded shader; throws Error for an unknown name.
VkShaderModule create_shader_module(VkDevice device, const std::string& shader);

}  // namespace speechface::vk
