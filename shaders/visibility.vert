#version 450
#extension GL_GOOGLE_include_directive : require
// Visibility pass: positions, and each triangle's number + 1 as a flat output. Everything
// else a pixel needs is fetched by the shading pass from the triangle the samples saw (and
// by the visibility pass's fragments of a cut-out card, cutout.glsl).
// The number reaches the fragment stage through the triangle's first corner, not as
// gl_PrimitiveID: a fragment stage that reads gl_PrimitiveID puts llvmpipe's draws through
// its primitive assembler (every triangle's vertices emitted anew with the ID), which cost
// the Face Cap head's pass about 4 of its 41 ms at 720p (docs/benchmarks.md). The pass's
// index buffer (HeadRenderer's visibility_indices) gives each triangle t a first corner of
// its own, index refined count + t, standing for the triangle's first vertex; its other two
// corners stay shared. A flat output is the first (provoking) vertex's.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Normals { vec4 nrm[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
layout(std430, binding = 5) readonly buffer Triangles { uint triangles[]; };
#include "shading.glsl"

layout(push_constant) uniform Draw { uint refined_count; } draw;
layout(location = 0) flat out uint triangle_plus_one;

void main() {
  uint v = uint(gl_VertexIndex), triangle = 0u;
  if (v >= draw.refined_count) {
    triangle = v - draw.refined_count + 1u;
    v = triangles[3u * (triangle - 1u)];
  }
  gl_Position = frame.view_proj * vec4(pos[v].xyz, 1.0);
  triangle_plus_one = triangle;
}
