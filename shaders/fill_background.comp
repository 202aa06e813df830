#version 450
#extension GL_GOOGLE_include_directive : require
// One workgroup per tile listed for filling: every pixel gets what the shading pass writes
// where no sample saw a surface (the background in the beauty, 0 in every other channel).
#include "tiles.glsl"
layout(local_size_x = 16, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer TileLists { uint lists[]; };
layout(std430, binding = 1) writeonly buffer Pixels { float pixels[]; };

layout(push_constant) uniform Params {
  vec4 background;
  uvec4 size;    // x width, y height, z tiles across, w floats per pixel
  ivec4 layout_; // x first float of the beauty (-1 absent), y tile count
} params;

void main() {
  const uint tile = lists[kFirstListed + uint(params.layout_.y) + gl_WorkGroupID.x];
  const uvec2 px = tile_pixel(tile, params.size.z, gl_LocalInvocationID.xy);
  if (px.x >= params.size.x || px.y >= params.size.y) return;
  const uint base = (px.y * params.size.x + px.x) * params.size.w;
  for (uint f = 0u; f < params.size.w; ++f) {
    const int c = int(f) - params.layout_.x;
    pixels[base + f] = params.layout_.x >= 0 && c >= 0 && c < 4 ? params.background[clamp(c, 0, 3)] : 0.0;
  }
}
