#version 450
#extension GL_GOOGLE_include_directive : require
// One invocation per tile: lists it for shading when a triangle may cover it, or for
// clearing to the background when it is empty now and its pixels may still hold a
// surface from an earlier frame (the frame's buffer lives as long as the renderer, and
// what tiles hold is remembered, so a still background is written once, not per frame).
// Counts each list's groups for its indirect dispatch. The lists' order varies from run to
// run; what is written per pixel does not depend on it.
#include "tiles.glsl"
layout(local_size_x = 256) in;

layout(std430, binding = 0) buffer TileFlags {
  uint covered[];  // per tile, then "every tile"; then per tile: its pixels hold the background
};
layout(std430, binding = 1) buffer TileLists { uint lists[]; };

layout(push_constant) uniform Params { uint tiles; } params;

void main() {
  const uint t = gl_GlobalInvocationID.x;
  if (t >= params.tiles) return;
  const uint holds_background = params.tiles + 1u + t;
  if (covered[t] != 0u || covered[params.tiles] != 0u) {
    lists[kFirstListed + atomicAdd(lists[kCoveredArgs], 1u)] = t;
    covered[holds_background] = 0u;
  } else if (covered[holds_background] == 0u) {
    lists[kFirstListed + params.tiles + atomicAdd(lists[kEmptyArgs], 1u)] = t;
    covered[holds_background] = 1u;
  }
}
