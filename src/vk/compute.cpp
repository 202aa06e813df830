#include "vk/compute.h"

#include "vk/embedded_shaders.h"

namespace speechface::vk {

namespace {
constexpr uint32_t kMaxSets = 64;
}

VkShaderModule create_shader_module(VkDevice device, const std::string& shader) {
  std::span<const uint32_t> code = embedded_shader(shader);
  if (code.empty()) throw Error("internal: no embedded shader named '" + shader + "'");
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = code.size_bytes();
  info.pCode = code.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), ("vkCreateShaderModule " + shader).c_str());
  return module;
}

ComputePipeline::ComputePipeline(const Context& ctx, const std::string& shader, uint32_t buffer_count,
                                 uint32_t push_constant_bytes, uint32_t sampler_count,
                                 std::span<const int32_t> specialization, uint32_t texel_buffer_count,
                                 uint32_t uniform_buffers)
    : device_(ctx.device()),
      buffer_count_(buffer_count),
      sampler_count_(sampler_count),
      texel_buffer_count_(texel_buffer_count),
      uniform_buffers_(uniform_buffers),
      push_constant_bytes_(push_constant_bytes) {
  try {
    module_ = create_shader_module(device_, shader);

    const uint32_t binding_count = buffer_count + sampler_count + texel_buffer_count;
    std::vector<VkDescriptorSetLayoutBinding> bindings(binding_count);
    for (uint32_t i = 0; i < binding_count; ++i)
      bindings[i] = {i, descriptor_type(i), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = binding_count;
    set_info.pBindings = bindings.data();
    check(vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    check(vkCreatePipelineLayout(device_, &layout_info, nullptr, &layout_), "vkCreatePipelineLayout");

    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module_;
    info.stage.pName = "main";
    std::vector<VkSpecializationMapEntry> entries(specialization.size());
    for (uint32_t i = 0; i < entries.size(); ++i) entries[i] = {i, i * 4u, 4u};
    VkSpecializationInfo constants{static_cast<uint32_t>(entries.size()), entries.data(),
                                   specialization.size_bytes(), specialization.data()};
    if (!specialization.empty()) info.stage.pSpecializationInfo = &constants;
    info.layout = layout_;
    check(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
          ("vkCreateComputePipelines " + shader).c_str());

    const VkDescriptorPoolSize pool_sizes[] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kMaxSets * std::max(buffer_count, 1u)},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kMaxSets * std::max(buffer_count, 1u)},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kMaxSets * std::max(sampler_count, 1u)},
        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kMaxSets * std::max(texel_buffer_count, 1u)}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = kMaxSets;
    pool_info.poolSizeCount = 4;
    pool_info.pPoolSizes = pool_sizes;
    check(vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool_), "vkCreateDescriptorPool");
  } catch (...) {
    release();
    throw;
  }
}

ComputePipeline::~ComputePipeline() { release(); }

VkDescriptorType ComputePipeline::descriptor_type(uint32_t binding) const {
  if (binding < buffer_count_) return buffer_descriptor_type(uniform_buffers_, binding);
  if (binding < buffer_count_ + sampler_count_) return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
}

void ComputePipeline::release() noexcept {
  destroy_pipeline_objects(device_, pool_, pipeline_, layout_, set_layout_);
  if (module_) vkDestroyShaderModule(device_, module_, nullptr);
  module_ = VK_NULL_HANDLE;
}

VkDescriptorSet ComputePipeline::descriptor_set_for(std::span<const Buffer* const> buffers,
                                                    std::span<const SampledImage> images,
                                                    std::span<const VkBufferView> texels) {
  std::vector<uint64_t> key;
  for (const Buffer* b : buffers) key.push_back(reinterpret_cast<uint64_t>(b->handle()));
  for (const SampledImage& i : images) {
    key.push_back(reinterpret_cast<uint64_t>(i.view));
    key.push_back(reinterpret_cast<uint64_t>(i.sampler));
  }
  for (VkBufferView t : texels) key.push_back(reinterpret_cast<uint64_t>(t));
  for (const auto& [k, set] : sets_)
    if (k == key) return set;
  if (sets_.size() >= kMaxSets) throw Error("internal: too many distinct buffer bindings for one pipeline");

  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool_;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &set_layout_;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(device_, &alloc, &set), "vkAllocateDescriptorSets");
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkDescriptorImageInfo> image_infos(images.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size() + images.size() + texels.size());
  for (size_t i = 0; i < writes.size(); ++i) {
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = static_cast<uint32_t>(i);
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = descriptor_type(static_cast<uint32_t>(i));
    if (i >= buffers.size() + images.size()) {
      writes[i].pTexelBufferView = &texels[i - buffers.size() - images.size()];
    } else if (i < buffers.size()) {
      infos[i] = {buffers[i]->handle(), 0, VK_WHOLE_SIZE};
      writes[i].pBufferInfo = &infos[i];
    } else {
      const SampledImage& image = images[i - buffers.size()];
      image_infos[i - buffers.size()] = {image.sampler, image.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      writes[i].pImageInfo = &image_infos[i - buffers.size()];
    }
  }
  vkUpdateDescriptorSets(device_, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
  sets_.emplace_back(std::move(key), set);
  return set;
}

void ComputePipeline::bind(VkCommandBuffer cmd, std::span<const Buffer* const> buffers, const void* constants,
                           std::span<const SampledImage> images, std::span<const VkBufferView> texels) {
  if (buffers.size() != buffer_count_ || images.size() != sampler_count_ || texels.size() != texel_buffer_count_)
    throw Error("internal: compute pass bound the wrong number of buffers, images or texel buffers");
  VkDescriptorSet set = descriptor_set_for(buffers, images, texels);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  if (push_constant_bytes_)
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes_, constants);
}

void ComputePipeline::dispatch(VkCommandBuffer cmd, std::span<const Buffer* const> buffers,
                               const void* constants, uint32_t groups_x, uint32_t groups_y,
                               std::span<const SampledImage> images, std::span<const VkBufferView> texels) {
  bind(cmd, buffers, constants, images, texels);
  vkCmdDispatch(cmd, groups_x, groups_y, 1);
}

void ComputePipeline::dispatch_indirect(VkCommandBuffer cmd, std::span<const Buffer* const> buffers,
                                        const void* constants, const Buffer& args, VkDeviceSize offset,
                                        std::span<const SampledImage> images, std::span<const VkBufferView> texels) {
  bind(cmd, buffers, constants, images, texels);
  vkCmdDispatchIndirect(cmd, args.handle(), offset);
}

}  // namespace speechface::vk

namespace speechface::vk {
VkDescriptorType buffer_descriptor_type(uint32_t uniform_buffers, uint32_t binding) {
  return binding < 32 && (uniform_buffers >> binding & 1u) ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                           : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

void compute_to_compute_barrier(VkCommandBuffer cmd) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                       nullptr, 0, nullptr);
}
}  // namespace speechface::vk
