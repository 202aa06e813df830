#include "render/head_renderer.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <span>

#include "core/object_kind.h"
#include "core/parallel.h"
#include "render/textures.h"
#include "render/cryptomatte.h"
#include "scene/animation.h"
#include "scene/materials.h"
#include "vk/compute.h"
#include "vk/graphics.h"
#include "vk/image.h"
#include "vk/query_pool.h"

namespace speechface::render {

namespace {

// std430 mirrors of shaders/shading.glsl.
struct GpuLight {
  glm::vec4 position_type;
  glm::vec4 colour;
};
struct GpuMaterial {
  glm::vec4 base_colour, params, subsurface, eye_centre, eye_forward, iris_colour, lip_colour;
  // x, y: Cryptomatte ids (float bits) of the object's name and its material's; z: its
  // base-colour texture's layer + 1 (0: untextured)
  glm::uvec4 crypto;
};
struct GpuFrame {
  glm::mat4 view_proj, view;
  glm::mat4 light_view_proj[scene::kMaxShadowingLights];  // world -> each casting light's shadow map
  glm::mat4 inverse_view_proj;
  glm::vec4 camera_position, ambient, shadow;
  glm::vec4 pixel;  // x: the angle one pixel subtends at the image's centre (radians), for texture level of
                    // detail; y, z: the image's width and height in pixels; w: the samples per pixel
  glm::uvec4 counts;
  GpuLight lights[4];
  GpuMaterial materials[head::kMaxObjects];  // shading.glsl has the same count
  glm::vec4 sh[9];
};
static_assert(sizeof(GpuFrame) == 5 * 64 + 5 * 16 + 4 * 32 + head::kMaxObjects * 128 + 9 * 16, "GpuFrame must match shading.glsl");

// The per-vertex and per-triangle passes' workgroup (their shaders' local_size_x): lavapipe
// pays a start-up per workgroup, and 256 made the set-up and normals 1 ms (of 8.4) faster
// than 64 at the shipped head's 180k triangles (docs/benchmarks.md).
constexpr uint32_t kGroup = 256;
uint32_t groups(size_t n) { return static_cast<uint32_t>((n + kGroup - 1) / kGroup); }

template <class T>
vk::Buffer make_buffer(const vk::Context& ctx, const std::vector<T>& data, VkBufferUsageFlags extra = 0) {
  // Never zero-sized: a head without difference shapes still binds its (empty) delta list.
  vk::Buffer b(ctx, std::max<VkDeviceSize>(sizeof(T) * data.size(), 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | extra);
  if (!data.empty()) b.upload<T>(data);
  return b;
}

// The control points as the compute passes take them: xyz the rest position, w the
// vertex's share of the lips' colour, which morph, jaw and stencils carry through to the
// refined surface (one smooth attribute without a buffer of its own).
std::vector<glm::vec4> control_points(const head::HeadGeometry& head) {
  std::vector<glm::vec4> out(head.base.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = glm::vec4(head.base[i], head.lip_share.empty() ? 0.0f : head.lip_share[i]);
  return out;
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst) {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

VkRenderingAttachmentInfo colour_attachment(VkImageView view, VkClearColorValue clear = {}) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  a.clearValue.color = clear;
  return a;
}

VkRenderingAttachmentInfo depth_attachment(VkImageView view, bool keep) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  a.storeOp = keep ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
  a.clearValue.depthStencil = {1.0f, 0};
  return a;
}

// One draw of a raster pass: `count` indices from `first_index` with `pipeline`.
struct Draw {
  const vk::GraphicsPipeline* pipeline;
  uint32_t first_index, count;
};

// One raster pass: clear the attachments, the draws, end. `draws` may be empty: the pass
// only clears (a shadow map no light casts into). `push_constant`: what the pipelines that
// have one get (the visibility pass's, the refined vertex count: visibility.vert).
void draw_pass(VkCommandBuffer cmd, std::span<const Draw> draws, const vk::Buffer& triangles, uint32_t width,
               uint32_t height, std::span<const VkRenderingAttachmentInfo> colours, const VkRenderingAttachmentInfo& depth,
               uint32_t push_constant = 0) {
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {width, height}};
  info.layerCount = 1;
  info.colorAttachmentCount = static_cast<uint32_t>(colours.size());
  info.pColorAttachments = colours.data();
  info.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &info);
  const VkViewport vp{0, 0, static_cast<float>(width), static_cast<float>(height), 0, 1};
  const VkRect2D sc{{0, 0}, {width, height}};
  for (const Draw& d : draws) {
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
    d.pipeline->bind(cmd, &push_constant);
    vkCmdBindIndexBuffer(cmd, triangles.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, d.count, 1, d.first_index, 0, 0);
  }
  vkCmdEndRendering(cmd);
}

VkSampleCountFlagBits sample_bits(const vk::Context& ctx, int samples) {
  const VkSampleCountFlags offered =
      ctx.limits().framebufferColorSampleCounts & ctx.limits().framebufferDepthSampleCounts;
  const VkSampleCountFlagBits bits = static_cast<VkSampleCountFlagBits>(samples);
  if ((samples != 1 && samples != 4 && samples != 8) || !(offered & bits)) {
    std::string list;
    for (int s : {1, 2, 4, 8, 16})
      if (offered & static_cast<VkSampleCountFlags>(s)) list += (list.empty() ? "" : ", ") + std::to_string(s);
    throw Error("render: " + std::to_string(samples) + " MSAA samples requested; " + ctx.info().name +
                " offers " + list);
  }
  return bits;
}

// The visibility target: each sample's triangle + 1 as a float (0 = nothing).
constexpr VkFormat kVisibilityFormat = VK_FORMAT_R32_SFLOAT;
// Casting light k's map a side: the key's (k = 0) as the settings say; a second light's (a
// rim's) half that. Its edges are hard (one lookup: lighting.glsl) and lie where the light
// grazes; a quarter of the texels makes its pass about a quarter of the key's.
uint32_t shadow_map_size(const scene::RenderSettings& s, size_t k) {
  const uint32_t key = static_cast<uint32_t>(s.shadow_map_size);
  return k == 0 ? key : std::max<uint32_t>(64, key / 2);
}

// Buffer binding 4 of the raster and shading passes, the frame's parameters (GpuFrame,
// shading.glsl's Frame), is a uniform buffer.
constexpr uint32_t kFrameUniform = 1u << 4;

constexpr VkFormat kFloorFormat = VK_FORMAT_R16G16B16A16_SFLOAT;  // the raster floor's target

// The shading pass's push constants (shade.glsl's Params).
struct ShadeParams {
  glm::vec4 background;
  glm::uvec4 size;  // width, height, tiles across, unused
};

// Screen tiles of the shading pass (shaders/tiles.glsl): its workgroup size.
constexpr uint32_t kTileWidth = 16, kTileHeight = 8;
constexpr uint32_t kTileListHeader = 6;  // two VkDispatchIndirectCommand: covered, to clear
constexpr uint32_t kOtherSheetsHeader = 4;  // a VkDispatchIndirectCommand, then the count

struct TriangleSetupParams {
  glm::mat4 view_proj;
  glm::uvec4 size;     // width, height, tiles across, triangles
  glm::uvec4 hidden;   // x: bit i set when object i is hidden (head::kMaxObjects <= 32)
};
struct FillParams {
  glm::vec4 background;
  glm::uvec4 size;     // width, height, tiles across, floats per pixel
  glm::ivec4 layout;   // first float of the beauty (-1 absent), tile count
};

// The shadow map's casters: coarser levels of the same surface (head::HeadGeometry's
// coarse_triangles: a quarter or a sixteenth of the triangles; the pass costs per triangle
// on lavapipe) where the head has them, else the triangles themselves.
// Per object: whether it is a cut-out card (hair kind: brows, lashes, hair; scene/materials.h).
std::vector<char> card_objects(const head::HeadGeometry& head) {
  std::vector<char> card;
  for (const std::string& o : head.objects) card.push_back(scene::material_key(o) == "hair");
  return card;
}

// The visibility pass's index buffer: the head's triangles, each one's first corner an
// index of its own, the refined vertex count + the triangle's number (visibility.vert says
// why and reads it back).
std::vector<uint32_t> visibility_indices(const head::HeadGeometry& head) {
  std::vector<uint32_t> indices = head.triangles;
  const uint32_t own_corners = static_cast<uint32_t>(head.refined_count());
  for (size_t t = 0; t < head.triangle_count(); ++t) indices[3 * t] = own_corners + static_cast<uint32_t>(t);
  return indices;
}

// An index buffer and how many indices it holds.
struct IndexBuffer {
  vk::Buffer buffer;
  uint32_t count;
};

// Cards cast none: MakeHuman's own materials say so, and a card's shadow would be its whole
// rectangle.
IndexBuffer shadow_casters(const vk::Context& ctx, const head::HeadGeometry& head, const std::vector<char>& card) {
  const std::vector<uint32_t>& all = head.coarse_triangles.empty() ? head.triangles : head.coarse_triangles;
  std::vector<char> card_vertex(head.refined_count(), 0);
  for (size_t t = 0; t < head.triangle_count(); ++t)
    if (card[head.triangle_object[t]])
      for (size_t k = 0; k < 3; ++k) card_vertex[head.triangles[3 * t + k]] = 1;
  std::vector<uint32_t> casters;
  for (size_t i = 0; i + 2 < all.size(); i += 3)
    if (!card_vertex[all[i]]) casters.insert(casters.end(), all.begin() + static_cast<long>(i), all.begin() + static_cast<long>(i) + 3);
  return {make_buffer(ctx, casters, VK_BUFFER_USAGE_INDEX_BUFFER_BIT), static_cast<uint32_t>(casters.size())};
}

// What of the shading pass's code a frame runs (shade.glsl's constants 9-13): textured
// eyes, an environment's SH, the key's penumbra, the shadow maps cast, textured surfaces
// other than eyes. lavapipe pays for code a frame never enters, each of these about 1 ms of
// the character's 35 ms of shading (docs/benchmarks.md), so the pass is built for the parts
// a frame has, on the first frame that has them.
struct ShadingFeatures {
  bool eye_textures = false, environment = false, soft_key = false, surface_textures = false;
  uint32_t shadow_maps = 0;
  uint32_t key() const {
    return (eye_textures ? 1u : 0u) | (environment ? 2u : 0u) | (soft_key ? 4u : 0u) | (surface_textures ? 8u : 0u) |
           shadow_maps << 4;
  }
};

ShadingFeatures shading_features(const GpuFrame& f) {
  ShadingFeatures s;
  for (const GpuMaterial& m : f.materials) {
    s.eye_textures |= m.params.z > 0.5f && m.crypto.z > 0u;
    s.surface_textures |= m.params.z < 0.5f && m.crypto.z > 0u;
  }
  s.environment = f.counts.y == 1u;
  s.soft_key = f.shadow.y > 0.0f;
  s.shadow_maps = f.counts.z;
  return s;
}

// shade.glsl's specialization constants: samples, floats per pixel, each AOV's first float
// in the frame's layout (-1 absent), then the frame's features, in constant_id order.
std::vector<int32_t> shade_constants(const AovLayout& layout, int samples, const ShadingFeatures& features) {
  std::vector<int32_t> c = {samples, layout.floats_per_pixel};
  for (Aov a : {Aov::beauty, Aov::depth, Aov::normal, Aov::albedo, Aov::id, Aov::cryptomatte, Aov::motion})
    c.push_back(layout.offset[static_cast<size_t>(a)]);
  for (bool on : {features.eye_textures, features.environment, features.soft_key}) c.push_back(on ? 1 : 0);
  c.push_back(static_cast<int32_t>(features.shadow_maps));
  c.push_back(features.surface_textures ? 1 : 0);
  return c;
}

}  // namespace

struct HeadRenderer::Impl {
  const vk::Context& ctx;
  scene::RenderSettings settings;
  AovLayout layout;
  size_t control_count, refined_count, triangle_count;
  int components;
  head::HeadGeometry meta;  // sizes, ranges, jaw, object centres (the big arrays live on the GPU)
  std::vector<char> card;   // per object: a cut-out card (card_objects)
  std::vector<glm::uvec2> crypto_hashes;  // per object: Cryptomatte ids of its name and its material's
  glm::vec3 bounds_centre{0.0f};
  float bounds_radius = 1.0f;

  vk::Buffer base, delta_offsets, deltas, shares, morphed, jaw_weight, deformed;
  vk::Buffer stencil_offsets, stencil_indices, stencil_weights, refined, previous_refined;
  vk::Buffer triangles, visibility_triangles;  // the head's, and the visibility pass's (visibility_indices)
  IndexBuffer shadow_triangles;  // the shadow map's casters
  vk::Buffer vertex_face_offsets, vertex_faces, normals, corner_uvs, triangle_object, frame, pixels;
  uint32_t tiles_across, tile_count;
  // shaders/tiles.glsl. The flags: per tile "covered" (cleared each frame), "every tile",
  // then per tile "holds the background" (kept from frame to frame, like `pixels`).
  vk::Buffer tile_flags, tile_lists;
  // Per refined triangle (triangle_setup.comp): its area-weighted normal, and the shading
  // pass's barycentric planes, unit normal and object (three vec4).
  vk::Buffer face_normals, setup;
  // The pixels that see more than one sheet of surface, for the second shading pass
  // (shade.glsl's OtherSheets: a dispatch, a count, then up to one entry per pixel, 2 uints).
  vk::Buffer other_sheets;
  // What the shading pass reads per pixel, as texels (vk::TexelView says why; shade.glsl).
  vk::TexelView setup_texels, position_texels, normal_texels, corner_texels, corner_uv_texels;
  vk::TexelView deformed_texels, stencil_offset_texels, stencil_index_texels, stencil_weight_texels;  // stencil.comp's
  vk::TexelView triangle_object_texels, face_normal_texels, vertex_face_offset_texels,
      vertex_face_texels;  // triangle_setup's, normals.comp's
  vk::ComputePipeline morph, jaw, stencil, triangle_setup, normal_pass, list_tiles, fill_background;
  // The shading passes (the first, and the second for the other sheets) for each set of
  // ShadingFeatures a frame has had, by ShadingFeatures::key.
  struct ShadingPasses {
    ShadingPasses(const vk::Context& c, int samples, const std::vector<int32_t>& constants)
        : first(c, samples == 1 ? "shade_single.comp" : "shade.comp", 6, sizeof(ShadeParams), 4, constants, 6,
                kFrameUniform),
          others(c, "shade_others.comp", 6, sizeof(ShadeParams), 4, constants, 6, kFrameUniform) {}
    vk::ComputePipeline first, others;
  };
  std::map<uint32_t, std::unique_ptr<ShadingPasses>> shading;
  VkSampleCountFlagBits samples;
  std::unique_ptr<vk::Image> visibility, depth, floor_target;
  // One shadow map per casting light (scene::kMaxShadowingLights), and the pipeline that draws
  // it (shadow.glsl's SHADOW_MAP picks the light): the key's, cleared every frame (far = lit),
  // and a second light's, drawn only on frames where a second light casts.
  struct ShadowMap {
    std::unique_ptr<vk::Image> image;
    std::unique_ptr<vk::GraphicsPipeline> pipeline;
  };
  std::array<ShadowMap, scene::kMaxShadowingLights> shadow_maps;
  vk::Sampler shadow_sampler, visibility_sampler, texture_sampler;
  // The objects' base-colour textures as one array (render/textures.h; a white texel when
  // none has one) and each object's layer + 1 (0: untextured).
  std::unique_ptr<vk::Image> textures;
  std::vector<uint32_t> texture_layer;
  std::vector<uint32_t> cut_out;  // per object: 1 where its texture's alpha cuts it out (shaders/cutout.glsl)
  std::unique_ptr<vk::GraphicsPipeline> visibility_pipeline, cutout_pipeline, flat_pipeline;
  std::vector<std::pair<Draw, uint32_t>> visibility_draws;  // (draw, its object): opaque objects, then the cut-out cards
  // The instants a frame's stages end at, and the raster floor's pass (bench_render).
  std::unique_ptr<vk::TimestampQueries> frame_clock, floor_clock;

  Impl(const vk::Context& c, const head::HeadGeometry& head, const scene::RenderSettings& s,
       const std::vector<std::string>& aovs)
      : ctx(c),
        settings(s),
        layout(aov_layout(aovs)),
        control_count(head.base.size()),
        refined_count(head.refined_count()),
        triangle_count(head.triangle_count()),
        components(head.components),
        card(card_objects(head)),
        base(make_buffer(c, control_points(head))),
        delta_offsets(make_buffer(c, head.delta_offsets)),
        deltas(make_buffer(c, head.deltas)),
        shares(c, std::max<VkDeviceSize>(sizeof(float) * head.target_count(), 16)),
        morphed(c, sizeof(glm::vec4) * head.base.size()),
        jaw_weight(make_buffer(c, head.jaw_weight)),
        deformed(c, sizeof(glm::vec4) * head.base.size(),
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        stencil_offsets(make_buffer(c, head.stencil_offsets, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        stencil_indices(make_buffer(c, head.stencil_indices, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        stencil_weights(make_buffer(c, head.stencil_weights, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        refined(c, sizeof(glm::vec4) * head.refined_count(),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                    VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        previous_refined(c, sizeof(glm::vec4) * head.refined_count(),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT),
        triangles(make_buffer(c, head.triangles,
                              VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        visibility_triangles(make_buffer(c, visibility_indices(head), VK_BUFFER_USAGE_INDEX_BUFFER_BIT)),
        shadow_triangles(shadow_casters(c, head, card)),
        vertex_face_offsets(make_buffer(c, head.vertex_face_offsets, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        vertex_faces(make_buffer(c, head.vertex_faces, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        normals(c, sizeof(glm::vec4) * head.refined_count(),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        corner_uvs(make_buffer(c, head.corner_uvs, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        triangle_object(make_buffer(c, head.triangle_object, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)),
        frame(c, sizeof(GpuFrame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
        pixels(c, sizeof(float) * static_cast<VkDeviceSize>(s.width) * s.height * layout.floats_per_pixel),
        tiles_across((static_cast<uint32_t>(s.width) + kTileWidth - 1) / kTileWidth),
        tile_count(tiles_across * ((static_cast<uint32_t>(s.height) + kTileHeight - 1) / kTileHeight)),
        tile_flags(make_buffer(c, std::vector<uint32_t>(2 * tile_count + 1, 0u), VK_BUFFER_USAGE_TRANSFER_DST_BIT)),
        tile_lists(c, sizeof(uint32_t) * (kTileListHeader + 2 * tile_count),
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                       VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT),
        face_normals(c, sizeof(glm::vec4) * head.triangle_count(),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        setup(c, 3 * sizeof(glm::vec4) * head.triangle_count(),
              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        other_sheets(c, sizeof(uint32_t) * (kOtherSheetsHeader + 2 * static_cast<VkDeviceSize>(s.width) * s.height),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                         VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT),
        setup_texels(c, setup, VK_FORMAT_R32G32B32A32_SFLOAT),
        position_texels(c, refined, VK_FORMAT_R32G32B32A32_SFLOAT),
        normal_texels(c, normals, VK_FORMAT_R32G32B32A32_SFLOAT),
        corner_texels(c, triangles, VK_FORMAT_R32_UINT),
        corner_uv_texels(c, corner_uvs, VK_FORMAT_R32G32_SFLOAT),
        deformed_texels(c, deformed, VK_FORMAT_R32G32B32A32_SFLOAT),
        stencil_offset_texels(c, stencil_offsets, VK_FORMAT_R32_UINT),
        stencil_index_texels(c, stencil_indices, VK_FORMAT_R32_UINT),
        stencil_weight_texels(c, stencil_weights, VK_FORMAT_R32_SFLOAT),
        triangle_object_texels(c, triangle_object, VK_FORMAT_R32_UINT),
        face_normal_texels(c, face_normals, VK_FORMAT_R32G32B32A32_SFLOAT),
        vertex_face_offset_texels(c, vertex_face_offsets, VK_FORMAT_R32_UINT),
        vertex_face_texels(c, vertex_faces, VK_FORMAT_R32_UINT),
        morph(c, "morph.comp", 5, sizeof(uint32_t)),
        jaw(c, "jaw.comp", 3, 2 * sizeof(glm::vec4) + sizeof(uint32_t)),
        stencil(c, "stencil.comp", 1, sizeof(uint32_t), 0, {}, 4),
        triangle_setup(c, "triangle_setup.comp", 3, sizeof(TriangleSetupParams), 0, {}, 3),
        normal_pass(c, "normals.comp", 1, sizeof(uint32_t), 0, {}, 3),
        list_tiles(c, "list_tiles.comp", 2, sizeof(uint32_t)),
        fill_background(c, "fill_background.comp", 2, sizeof(FillParams)),
        samples(sample_bits(c, s.samples)),
        shadow_sampler(c, true),
        visibility_sampler(c, false),
        texture_sampler(c, vk::Sampler::Mipmapped{}) {
    meta.components = head.components;
    meta.weight_min = head.weight_min;
    meta.weight_max = head.weight_max;
    meta.jaw_axis = glm::normalize(head.jaw_axis);
    meta.jaw_pivot = head.jaw_pivot;
    meta.objects = head.objects;
    meta.shape_names = head.shape_names;
    meta.object_centre = head.object_centre;
    {
      // An eye's texture is read by the gaze angle (shade.glsl), so it is its iris, centred;
      // one that shows no iris leaves the procedural eye, said rather than drawn wrong.
      std::vector<head::ObjectTexture> object_textures = head.object_textures;
      for (size_t o = 0; o < object_textures.size() && o < head.objects.size(); ++o) {
        if (object_textures[o].empty() || object_kind(head.objects[o]) != "eyes") continue;
        if (const std::optional<IrisDisc> iris = find_iris(object_textures[o])) {
          object_textures[o] = centred_iris(object_textures[o], *iris);
        } else {
          std::fprintf(stderr, "render: %s's texture shows no iris (a near-black pupil in a lighter ring): the "
                       "procedural eye instead\n", head.objects[o].c_str());
          object_textures[o] = {};
        }
      }
      TextureArrayTexels t = texture_array_texels(object_textures, head.objects.size());
      textures = std::make_unique<vk::Image>(c, t.width, t.height, VK_FORMAT_R8G8B8A8_SRGB,
                                             VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                             static_cast<uint32_t>(t.levels.size()), t.mip_levels);
      vk::upload_texels(c, *textures, t.levels);
      texture_layer = std::move(t.object_layer);
    }
    for (size_t o = 0; o < head.objects.size(); ++o) {
      crypto_hashes.emplace_back(cryptomatte_hash(head.objects[o]), cryptomatte_hash(scene::material_key(head.objects[o])));
      cut_out.push_back(card[o] && texture_layer[o] > 0 ? 1u : 0u);
    }

    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : head.base) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    bounds_centre = 0.5f * (lo + hi);
    bounds_radius = 0.6f * glm::length(hi - lo);  // padded: deformation may leave the base's box

    const uint32_t w = static_cast<uint32_t>(s.width), h = static_cast<uint32_t>(s.height);
    visibility = std::make_unique<vk::Image>(
        c, w, h, kVisibilityFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, samples);
    depth = std::make_unique<vk::Image>(c, w, h, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                        samples);
    for (size_t k = 0; k < shadow_maps.size(); ++k) {
      const uint32_t size = shadow_map_size(s, k);
      shadow_maps[k].image = std::make_unique<vk::Image>(
          c, size, size, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
    }
    // The shading pass binds every map on every frame; frames without a second casting light
    // never read its map, but its layout must be one a sampler may see.
    c.run_commands([&](VkCommandBuffer cmd) {
      for (size_t k = 1; k < shadow_maps.size(); ++k)
        shadow_maps[k].image->transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });

    const std::vector<const vk::Buffer*> raster_buffers = {&refined, &normals, &corner_uvs, &triangle_object, &frame,
                                                           &triangles};
    vk::GraphicsPipelineDesc shadow_desc;
    shadow_desc.storage_buffers = 6;
    shadow_desc.uniform_buffers = kFrameUniform;
    shadow_desc.depth_bias = true;
    // The map keeps the surfaces facing away from the light: a lit surface then never
    // compares against itself (no acne), everything behind an occluder still sees its far
    // side, and the pass rasterises half the triangles (13 -> 8 ms at 720p). The light's
    // projection has no y flip (the camera's has: Vulkan's framebuffer y points down), so a
    // face turned to the light is clockwise in the map: a back face for the pipeline's
    // counter-clockwise front. Culling front faces (until 2026-12-24) kept the lit
    // surfaces: the penumbra's taps, 1 mm to the side on a slanted cheek, then compared it
    // against its own coarse facets (a faint grid of acne, a step on the nose's midline).
    shadow_desc.cull = VK_CULL_MODE_BACK_BIT;
    for (size_t k = 0; k < shadow_maps.size(); ++k) {
      shadow_desc.vertex_shader = k == 0 ? "shadow.vert" : "shadow_second.vert";
      shadow_maps[k].pipeline = std::make_unique<vk::GraphicsPipeline>(c, shadow_desc);
      shadow_maps[k].pipeline->bind_resources(raster_buffers, {});
    }

    vk::GraphicsPipelineDesc visibility_desc;
    visibility_desc.vertex_shader = "visibility.vert";
    visibility_desc.fragment_shader = "visibility.frag";
    visibility_desc.storage_buffers = 6;
    visibility_desc.uniform_buffers = kFrameUniform;
    visibility_desc.push_constant_bytes = sizeof(uint32_t);
    visibility_desc.color_formats = {kVisibilityFormat};
    visibility_desc.samples = samples;
    visibility_pipeline = std::make_unique<vk::GraphicsPipeline>(c, visibility_desc);
    visibility_pipeline->bind_resources(raster_buffers, {});
    // The cut-out cards in draws of their own, after the opaque triangles: a fragment stage
    // that can discard (and reads a texture) would cost every opaque fragment its early depth
    // test (raster 59 -> 108 ms at 720p on lavapipe, one pipeline for both).
    vk::GraphicsPipelineDesc cutout_desc = visibility_desc;
    cutout_desc.fragment_shader = "cutout.frag";
    cutout_desc.samplers = 1;
    cutout_desc.alpha_to_coverage = false;  // cutout.frag writes its own, dithered
    cutout_pipeline = std::make_unique<vk::GraphicsPipeline>(c, cutout_desc);
    cutout_pipeline->bind_resources(raster_buffers, {{textures->view(), texture_sampler.handle()}});
    // A draw per run of one object's triangles (a head's objects are contiguous), the
    // opaque ones first; a frame leaves out the objects its materials hide.
    std::vector<std::pair<Draw, uint32_t>> opaque, cards;
    for (size_t t = 0; t < head.triangle_count();) {
      const uint32_t object = head.triangle_object[t];
      size_t end = t;
      while (end < head.triangle_count() && head.triangle_object[end] == object) ++end;
      (card[object] ? cards : opaque)
          .push_back({{card[object] ? cutout_pipeline.get() : visibility_pipeline.get(), static_cast<uint32_t>(3 * t),
                       static_cast<uint32_t>(3 * (end - t))},
                      object});
      t = end;
    }
    visibility_draws = std::move(opaque);
    visibility_draws.insert(visibility_draws.end(), cards.begin(), cards.end());

    frame_clock = std::make_unique<vk::TimestampQueries>(
        c, std::vector<std::string>{"start", "morph", "jaw", "stencil", "normals", "shadow", "raster", "shade"});
    floor_clock = std::make_unique<vk::TimestampQueries>(c, std::vector<std::string>{"start", "end"});
  }

  void record_deform(VkCommandBuffer cmd, bool timestamps) {
    auto stamp = [&](const char* instant) {
      if (timestamps) frame_clock->write(cmd, instant);
    };
    const uint32_t nc = static_cast<uint32_t>(control_count), nr = static_cast<uint32_t>(refined_count);
    if (timestamps) frame_clock->reset(cmd);
    stamp("start");
    const vk::Buffer* morph_io[] = {&base, &delta_offsets, &deltas, &shares, &morphed};
    morph.dispatch(cmd, morph_io, &nc, groups(nc));
    vk::compute_to_compute_barrier(cmd);
    stamp("morph");
    struct {
      glm::vec4 pivot, axis_angle;
      uint32_t count;
    } jaw_params{glm::vec4(meta.jaw_pivot, 0.0f), glm::vec4(meta.jaw_axis, jaw_angle), nc};
    const vk::Buffer* jaw_io[] = {&morphed, &jaw_weight, &deformed};
    jaw.dispatch(cmd, jaw_io, &jaw_params, groups(nc));
    vk::compute_to_compute_barrier(cmd);
    stamp("jaw");
    const vk::Buffer* stencil_io[] = {&refined};
    const VkBufferView stencil_texels[] = {stencil_offset_texels.handle(), deformed_texels.handle(),
                                           stencil_index_texels.handle(), stencil_weight_texels.handle()};
    stencil.dispatch(cmd, stencil_io, &nr, groups(nr), 1, {}, stencil_texels);
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT);
    stamp("stencil");
  }

  // What a frame seen through `view_proj` needs of the deformed surface: each triangle's
  // set-up and screen tiles (triangle_setup.comp; the tile lists start empty), then the
  // vertex normals from the triangles' normals.
  void record_surface(VkCommandBuffer cmd, const glm::mat4& view_proj, uint32_t hidden_objects) {
    const uint32_t w = static_cast<uint32_t>(settings.width), h = static_cast<uint32_t>(settings.height);
    vkCmdFillBuffer(cmd, tile_flags.handle(), 0, sizeof(uint32_t) * (tile_count + 1), 0);
    const uint32_t no_groups[kTileListHeader] = {0, 1, 1, 0, 1, 1};
    vkCmdUpdateBuffer(cmd, tile_lists.handle(), 0, sizeof no_groups, no_groups);
    const uint32_t no_others[kOtherSheetsHeader] = {0, 1, 1, 0};
    vkCmdUpdateBuffer(cmd, other_sheets.handle(), 0, sizeof no_others, no_others);
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    const uint32_t nt = static_cast<uint32_t>(triangle_count), nr = static_cast<uint32_t>(refined_count);
    const TriangleSetupParams params{view_proj, glm::uvec4(w, h, tiles_across, nt), glm::uvec4(hidden_objects, 0, 0, 0)};
    const vk::Buffer* setup_io[] = {&face_normals, &setup, &tile_flags};
    const VkBufferView setup_in[] = {position_texels.handle(), corner_texels.handle(), triangle_object_texels.handle()};
    triangle_setup.dispatch(cmd, setup_io, &params, groups(nt), 1, {}, setup_in);
    vk::compute_to_compute_barrier(cmd);
    const vk::Buffer* normal_io[] = {&normals};
    const VkBufferView normal_in[] = {vertex_face_offset_texels.handle(), face_normal_texels.handle(),
                                      vertex_face_texels.handle()};
    normal_pass.dispatch(cmd, normal_io, &nr, groups(nr), 1, {}, normal_in);
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT |
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
  }

  ShadingPasses& shading_for(const ShadingFeatures& features) {
    std::unique_ptr<ShadingPasses>& passes = shading[features.key()];
    if (!passes) {
      passes = std::make_unique<ShadingPasses>(ctx, settings.samples, shade_constants(layout, settings.samples, features));
    }
    return *passes;
  }

  void upload_face(const scene::FaceState& face) {
    std::vector<float> shape_shares;
    for (const std::string& name : meta.shape_names) shape_shares.push_back(scene::shape_share(face, name));
    const std::vector<float> s = head::target_shares(meta, face.weights, shape_shares);
    if (!s.empty()) shares.upload<float>(s);
    jaw_angle = face.jaw_radians;
  }

  float jaw_angle = 0.0f;
};

HeadRenderer::HeadRenderer(const vk::Context& ctx, const head::HeadGeometry& head, const scene::RenderSettings& settings,
                           const std::vector<std::string>& aovs) {
  head.validate();
  if (settings.width <= 0 || settings.height <= 0 || settings.width > 16384 || settings.height > 16384)
    throw Error("render: image size must be 1..16384 pixels a side");
  // The visibility target holds triangle + 1 as a float: exact up to 2^24.
  if (head.triangle_count() >= (size_t{1} << 24))
    throw Error("render: " + std::to_string(head.triangle_count()) +
                " refined triangles; at most 16777215 (lower the subdivision level)");
  // The visibility pass's indices run to the refined count + the triangle count
  // (visibility_indices); Vulkan guarantees indices up to 2^24 - 1 only.
  const uint64_t indices = uint64_t{head.refined_count()} + head.triangle_count();
  if (indices > uint64_t{ctx.limits().maxDrawIndexedIndexValue} + 1)
    throw Error("render: " + std::to_string(head.refined_count()) + " refined vertices and " +
                std::to_string(head.triangle_count()) + " triangles need vertex indices up to " +
                std::to_string(indices - 1) + "; " + ctx.info().name + " draws up to " +
                std::to_string(ctx.limits().maxDrawIndexedIndexValue) + " (lower the subdivision level)");
  impl_ = std::make_unique<Impl>(ctx, head, settings, aovs);
}

const AovLayout& HeadRenderer::layout() const { return impl_->layout; }

HeadRenderer::~HeadRenderer() = default;

double HeadRenderer::raster_floor_ms() {
  Impl& r = *impl_;
  if (!r.flat_pipeline) {
    vk::GraphicsPipelineDesc d;
    d.vertex_shader = "floor.vert";
    d.fragment_shader = "flat.frag";
    d.storage_buffers = 5;
    d.uniform_buffers = kFrameUniform;
    d.color_formats = {kFloorFormat};
    d.samples = r.samples;
    r.flat_pipeline = std::make_unique<vk::GraphicsPipeline>(r.ctx, d);
    r.flat_pipeline->bind_resources({&r.refined, &r.normals, &r.corner_uvs, &r.triangle_object, &r.frame}, {});
  }
  const uint32_t w = static_cast<uint32_t>(r.settings.width), h = static_cast<uint32_t>(r.settings.height);
  // The first time twice, timing the second: the first touches the new target's memory
  // (page faults on the CPU's memory for lavapipe), which no frame of a render pays.
  const bool fresh = !r.floor_target;
  if (fresh)
    r.floor_target = std::make_unique<vk::Image>(r.ctx, w, h, kFloorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, r.samples);
  double ms = 0.0;
  for (int pass = fresh ? 0 : 1; pass < 2; ++pass) {
    r.ctx.run_commands([&](VkCommandBuffer cmd) {
      r.floor_clock->reset(cmd);
      vk::Image& target = *r.floor_target;
      target.transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
      r.depth->transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
      r.floor_clock->write(cmd, "start", VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT);
      const VkRenderingAttachmentInfo colour = colour_attachment(target.view());
      const Draw all{r.flat_pipeline.get(), 0, static_cast<uint32_t>(r.triangle_count * 3)};
      draw_pass(cmd, {&all, 1}, r.triangles, w, h, {&colour, 1}, depth_attachment(r.depth->view(), false));
      r.floor_clock->write(cmd, "end");
    });
    r.floor_clock->read();
    ms = r.floor_clock->elapsed_ms("start", "end");
  }
  return ms;
}

std::vector<glm::vec3> HeadRenderer::deform(const scene::FaceState& face) {
  impl_->upload_face(face);
  impl_->ctx.run_commands([&](VkCommandBuffer cmd) { impl_->record_deform(cmd, false); });
  std::vector<glm::vec3> out(impl_->refined_count);
  auto p = impl_->refined.as<glm::vec4>();
  for (size_t i = 0; i < out.size(); ++i) out[i] = glm::vec3(p[i]);
  return out;
}

namespace {

glm::mat4 light_matrix(const scene::Light& key, glm::vec3 centre, float radius) {
  if (key.type == scene::Light::Type::directional) {
    const glm::vec3 dir = glm::normalize(key.direction);
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::mat4 view = glm::lookAtRH(centre + dir * (2.0f * radius), centre, up);
    return glm::orthoRH_ZO(-radius, radius, -radius, radius, 0.5f * radius, 3.5f * radius) * view;
  }
  const glm::vec3 to_centre = centre - key.position;
  const float dist = std::max(glm::length(to_centre), radius * 1.01f);
  const glm::vec3 dir = to_centre / glm::length(to_centre);
  const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const float fov = 2.0f * std::asin(std::min(radius / dist, 0.99f));
  return glm::perspectiveRH_ZO(fov, 1.0f, std::max(dist - radius, 1e-3f), dist + radius) *
         glm::lookAtRH(key.position, centre, up);
}

GpuFrame frame_params(const scene::Camera& camera, const Lighting& lighting, const scene::RenderSettings& settings,
                      const head::HeadGeometry& meta, glm::vec3 centre, float radius, const scene::EyeState& eyes) {
  GpuFrame f{};
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(camera.fov_y_degrees), aspect, camera.near_clip,
                                         camera.far_clip);
  proj[1][1] *= -1.0f;  // Vulkan's framebuffer y points down
  f.view = glm::lookAtRH(camera.position, camera.target, camera.up);
  f.view_proj = proj * f.view;
  f.inverse_view_proj = glm::inverse(f.view_proj);
  f.camera_position = glm::vec4(camera.position, 1.0f);
  f.ambient = glm::vec4(settings.ambient, 0.0f);
  // The shadow lookup starts this far out along the normal (shading.glsl): two texels of
  // the map across the head's bounds. The casters are a coarser level of the shaded surface
  // (head::HeadGeometry::coarse_triangles), whose chords pass up to a few tenths of a
  // millimetre inside or outside it, and thin parts (lids, nostrils, ears) have their far
  // side within a texel or two; without the offset both show as acne. Depth bias alone
  // cannot cover them where the light meets the surface squarely (its slope term
  // vanishes) without detaching shadows at grazing light.
  // y: the key light's penumbra, from the head's units into the map's uv (the orthographic
  // map spans 2 * radius; a point light's, about that at the head's centre). z: the second
  // map's offset, two of its texels.
  f.shadow = glm::vec4(2.0f * (2.0f * radius / static_cast<float>(shadow_map_size(settings, 0))),
                       settings.shadow_penumbra / (2.0f * radius),
                       2.0f * (2.0f * radius / static_cast<float>(shadow_map_size(settings, 1))), 0.0f);
  f.pixel = glm::vec4(2.0f * std::tan(0.5f * glm::radians(camera.fov_y_degrees)) / static_cast<float>(settings.height),
                      static_cast<float>(settings.width), static_cast<float>(settings.height), 0.0f);
  if (lighting.lights.size() > 4) throw Error("render: at most 4 lights are supported");
  if (lighting.materials.size() != meta.objects.size())
    throw Error("render: " + std::to_string(meta.objects.size()) + " objects but " +
                std::to_string(lighting.materials.size()) + " materials");
  if (std::count_if(lighting.lights.begin(), lighting.lights.end(), [](const scene::Light& l) { return l.shadow; }) >
      scene::kMaxShadowingLights)
    throw Error("render: at most " + std::to_string(scene::kMaxShadowingLights) + " lights cast shadows");
  // The casting lights in order: the first is the key (its map 0), the next map 1.
  uint32_t maps = 0;
  for (glm::mat4& m : f.light_view_proj) m = glm::mat4(1.0f);
  for (size_t i = 0; i < lighting.lights.size(); ++i) {
    const scene::Light& l = lighting.lights[i];
    const bool point = l.type == scene::Light::Type::point;
    if (l.shadow) f.light_view_proj[maps] = light_matrix(l, centre, radius);
    f.lights[i].position_type = glm::vec4(point ? l.position : glm::normalize(l.direction), point ? 1.0f : 0.0f);
    f.lights[i].colour = glm::vec4(l.colour * l.intensity, l.shadow ? static_cast<float>(++maps) : 0.0f);
  }
  f.counts = glm::uvec4(static_cast<uint32_t>(lighting.lights.size()), lighting.environment ? 1u : 0u, maps,
                        1u);  // w: shading.glsl's once_if
  if (lighting.environment)
    for (int k = 0; k < 9; ++k) f.sh[k] = glm::vec4((*lighting.environment)[static_cast<size_t>(k)], 0.0f);
  for (size_t i = 0; i < lighting.materials.size(); ++i) {
    const scene::Material& m = lighting.materials[i];
    GpuMaterial& g = f.materials[i];
    g.base_colour = glm::vec4(m.base_colour, m.roughness);
    g.params = glm::vec4(m.specular, m.wrap, m.eye ? 1.0f : 0.0f, m.subsurface);
    g.subsurface = glm::vec4(m.subsurface_tint, m.cavity_depth);
    g.eye_centre = glm::vec4(meta.object_centre[i], 1.0f);
    g.eye_forward = glm::vec4(scene::gaze_direction(eyes), glm::radians(m.iris_degrees));
    g.iris_colour = glm::vec4(m.iris_colour, 0.0f);
    g.lip_colour = glm::vec4(m.lip_colour, m.lip_colour.r >= 0.0f ? 1.0f : 0.0f);
  }
  return f;
}

}  // namespace

Image HeadRenderer::render(const scene::Camera& camera, const Lighting& lighting, const scene::FaceState& face,
                           const scene::FaceState* previous, std::vector<float> storage) {
  Impl& r = *impl_;
  // The previous frame's surface first (motion vectors interpolate it with the same
  // barycentrics); without one the surface has not moved.
  const bool motion = r.layout.has(Aov::motion);
  if (motion) {
    r.upload_face(previous ? *previous : face);
    r.ctx.run_commands([&](VkCommandBuffer cmd) {
      r.record_deform(cmd, false);
      VkBufferCopy copy{0, 0, r.refined.size()};
      vkCmdCopyBuffer(cmd, r.refined.handle(), r.previous_refined.handle(), 1, &copy);
    });
  }
  r.upload_face(face);
  GpuFrame params = frame_params(camera, lighting, r.settings, r.meta, r.bounds_centre, r.bounds_radius, face.eyes);
  params.pixel.w = static_cast<float>(r.samples);  // the samples a cut-out card dithers its coverage over
  for (size_t i = 0; i < r.crypto_hashes.size(); ++i)
    params.materials[i].crypto =
        glm::uvec4(r.crypto_hashes[i], r.texture_layer[i], lighting.materials[i].hidden ? 2u : r.cut_out[i]);
  std::memcpy(r.frame.data(), &params, sizeof params);
  const uint32_t casting = params.counts.z;  // lights casting shadows, a map each
  static_assert(head::kMaxObjects <= 32, "the hidden objects are a 32-bit mask");
  uint32_t hidden_objects = 0;
  for (size_t i = 0; i < lighting.materials.size(); ++i)
    if (lighting.materials[i].hidden) hidden_objects |= 1u << i;
  const uint32_t w = static_cast<uint32_t>(r.settings.width), h = static_cast<uint32_t>(r.settings.height);

  r.ctx.run_commands([&](VkCommandBuffer cmd) {
    r.record_deform(cmd, true);
    r.record_surface(cmd, params.view_proj, hidden_objects);
    r.frame_clock->write(cmd, "normals");

    // A shadow map per casting light; the key's is cleared to "far" (= lit) when none casts.
    for (size_t k = 0; k < r.shadow_maps.size(); ++k) {
      const bool casts = k < casting;
      if (k > 0 && !casts) continue;
      const Impl::ShadowMap& map = r.shadow_maps[k];
      const uint32_t size = shadow_map_size(r.settings, k);
      const Draw casters{map.pipeline.get(), 0, r.shadow_triangles.count};
      map.image->transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
      draw_pass(cmd, {&casters, casts ? 1u : 0u}, r.shadow_triangles.buffer, size, size, {},
                depth_attachment(map.image->view(), true));
      map.image->transition(cmd, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    }
    r.frame_clock->write(cmd, "shadow");

    // Visibility: every sample keeps the nearest triangle; nothing is shaded here.
    r.visibility->transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    r.depth->transition(cmd, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
    const VkRenderingAttachmentInfo ids = colour_attachment(r.visibility->view());
    std::vector<Draw> draws;
    for (const auto& [draw, object] : r.visibility_draws)
      if (!lighting.materials[object].hidden) draws.push_back(draw);
    draw_pass(cmd, draws, r.visibility_triangles, w, h, {&ids, 1}, depth_attachment(r.depth->view(), false),
              static_cast<uint32_t>(r.refined_count));
    r.visibility->transition(cmd, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    r.frame_clock->write(cmd, "raster");

    // Which screen tiles any triangle reaches (marked by triangle_setup.comp): only those
    // are shaded (shaders/tiles.glsl).
    const vk::Buffer* list_io[] = {&r.tile_flags, &r.tile_lists};
    r.list_tiles.dispatch(cmd, list_io, &r.tile_count, groups(r.tile_count));
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT);

    // Shading: each pixel's distinct sheets of surface shaded once, into the frame's
    // layout; empty tiles that may hold an earlier frame's surface get the background.
    const glm::vec4 background =
        r.settings.transparent ? glm::vec4(0.0f) : glm::vec4(r.settings.background, 1.0f);
    const uint32_t floats = static_cast<uint32_t>(r.layout.floats_per_pixel);
    const FillParams fill{background, glm::uvec4(w, h, r.tiles_across, floats),
                          glm::ivec4(r.layout.offset[static_cast<size_t>(Aov::beauty)], r.tile_count, 0, 0)};
    const vk::Buffer* fill_io[] = {&r.tile_lists, &r.pixels};
    r.fill_background.dispatch_indirect(cmd, fill_io, &fill, r.tile_lists, 3 * sizeof(uint32_t));
    const ShadeParams shade_params{background, glm::uvec4(w, h, r.tiles_across, 0)};
    const vk::Buffer* shade_io[] = {&r.pixels,         &r.tile_lists, &r.other_sheets,
                                    &r.triangle_object, &r.frame,      motion ? &r.previous_refined : &r.refined};
    static_assert(scene::kMaxShadowingLights == 2, "shade.glsl binds two shadow maps (bindings 6 and 9)");
    const vk::SampledImage images[] = {{r.shadow_maps[0].image->view(), r.shadow_sampler.handle()},
                                       {r.visibility->view(), r.visibility_sampler.handle()},
                                       {r.textures->view(), r.texture_sampler.handle()},
                                       {r.shadow_maps[1].image->view(), r.shadow_sampler.handle()}};
    const VkBufferView texels[] = {r.setup_texels.handle(), r.position_texels.handle(), r.normal_texels.handle(),
                                   r.corner_texels.handle(), r.corner_uv_texels.handle(), r.face_normal_texels.handle()};
    Impl::ShadingPasses& shading = r.shading_for(shading_features(params));
    shading.first.dispatch_indirect(cmd, shade_io, &shade_params, r.tile_lists, 0, images, texels);
    if (r.samples != VK_SAMPLE_COUNT_1_BIT) {  // one sample sees one sheet
      memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT);
      shading.others.dispatch_indirect(cmd, shade_io, &shade_params, r.other_sheets, 0, images, texels);
    }
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT);
    r.frame_clock->write(cmd, "shade");
  });

  r.frame_clock->read();
  auto ms = [&](const char* from, const char* to) { return r.frame_clock->elapsed_ms(from, to); };
  timings_ = {ms("start", "morph"),   ms("morph", "jaw"),     ms("jaw", "stencil"),  ms("stencil", "normals"),
              ms("normals", "shadow"), ms("shadow", "raster"), ms("raster", "shade"), 0.0};

  // The pixels are already interleaved in their final layout: one copy out of the mapping,
  // in two halves on two threads (44 MB at 720p: 2.6 -> 1.5 ms on this 2-core VM).
  const auto cpu_start = std::chrono::steady_clock::now();
  Image image;
  image.width = r.settings.width;
  image.height = r.settings.height;
  image.channels = r.layout.channels;
  image.pixels = std::move(storage);
  const size_t floats = static_cast<size_t>(w) * h * static_cast<size_t>(r.layout.floats_per_pixel);
  const float* mapped = static_cast<const float*>(r.pixels.data());
  image.pixels.resize(floats);
  parallel_for(2, 2, [&](size_t half) {
    const size_t begin = half * (floats / 2), end = half == 0 ? floats / 2 : floats;
    std::memcpy(image.pixels.data() + begin, mapped + begin, sizeof(float) * (end - begin));
  });
  timings_.readback = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cpu_start).count();
  return image;
}

}  // namespace speechface::render
