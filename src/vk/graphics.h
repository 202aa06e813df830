// A graphics pipeline for dynamic rendering that pulls its vertices from storage
// buffers (gl_VertexIndex), with one descriptor set: buffers at bindings 0..B-1 (storage,
// or uniform where the desc's mask says), combined image samplers after them, and a
// push-constant block.
#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <utility>
#include <vector>

#include "vk/buffer.h"

namespace speechface::vk {

struct GraphicsPipelineDesc {
  std::string vertex_shader;
  std::string fragment_shader;  // empty: depth-only (shadow maps)
  uint32_t storage_buffers = 0;  // buffer bindings 0..storage_buffers-1
  uint32_t uniform_buffers = 0;  // bit i: buffer binding i is a uniform buffer (vk::buffer_descriptor_type)
  uint32_t samplers = 0;
  uint32_t push_constant_bytes = 0;
  std::vector<VkFormat> color_formats;
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool depth_bias = false;  // slope-scaled bias for shadow maps
  // The fragment's alpha (output 0) chooses how many of its samples it covers.
  bool alpha_to_coverage = false;
};

class GraphicsPipeline {
 public:
  GraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc);
  ~GraphicsPipeline();
  GraphicsPipeline(const GraphicsPipeline&) = delete;
  GraphicsPipeline& operator=(const GraphicsPipeline&) = delete;

  // Points the descriptor set at these resources (once; they stay bound).
  void bind_resources(const std::vector<const Buffer*>& buffers,
                      const std::vector<std::pair<VkImageView, VkSampler>>& images);
  // Binds pipeline + set + push constants; the caller draws.
  void bind(VkCommandBuffer cmd, const void* constants) const;

 private:
  void release() noexcept;

  VkDevice device_ = VK_NULL_HANDLE;
  GraphicsPipelineDesc desc_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

// A sampler owned by one RAII object (linear, clamp; compare mode for shadow maps).
class Sampler {
 public:
  Sampler(const Context& ctx, bool depth_compare);
  // Textures: bilinear within and linear between mip levels, repeating (UVs wrap).
  struct Mipmapped {};
  Sampler(const Context& ctx, Mipmapped);
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  VkSampler handle() const { return sampler_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace speechface::vk
