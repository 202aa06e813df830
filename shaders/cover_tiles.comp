#version 450
#extension GL_GOOGLE_include_directive : require
// One invocation per refined triangle: marks every screen tile its projected box touches,
// padded by a pixel (a pixel's MSAA samples lie inside it; rounding). Conservative: a
// marked tile may see nothing, which the shading pass handles; an unmarked one is
// background for certain. A triangle reaching behind the camera marks every tile.
#include "tiles.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Triangles { uint tri[]; };
layout(std430, binding = 2) writeonly buffer TileFlags { uint covered[]; };  // per tile, then "every tile"

layout(push_constant) uniform Params {
  mat4 view_proj;
  uvec4 size;  // x width, y height, z tiles across, w triangles
} params;

void main() {
  const uint t = gl_GlobalInvocationID.x;
  if (t >= params.size.w) return;
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  bool behind = false;
  for (uint k = 0u; k < 3u; ++k) {
    vec4 c = params.view_proj * vec4(pos[tri[3u * t + k]].xyz, 1.0);
    behind = behind || !(c.w > 0.0);
    vec2 p = (c.xy / max(c.w, 1e-30) * 0.5 + 0.5) * vec2(params.size.xy);
    lo = min(lo, p);
    hi = max(hi, p);
  }
  const uint tiles = params.size.z * ((params.size.y + kTileHeight - 1u) / kTileHeight);
  if (behind) {
    covered[tiles] = 1u;
    return;
  }
  const vec2 last_pixel = vec2(params.size.xy) - 1.0;
  const vec2 first = max(floor(lo) - 1.0, vec2(0.0)), last = min(floor(hi) + 1.0, last_pixel);
  if (any(greaterThan(first, last))) return;  // off screen
  const uvec2 t0 = uvec2(first) / uvec2(kTileWidth, kTileHeight), t1 = uvec2(last) / uvec2(kTileWidth, kTileHeight);
  for (uint y = t0.y; y <= t1.y; ++y)
    for (uint x = t0.x; x <= t1.x; ++x) covered[y * params.size.z + x] = 1u;
}
