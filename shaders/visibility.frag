#version 450
#extension GL_GOOGLE_include_directive : require
// Visibility pass: each sample keeps the triangle it sees, as a float (exact below 2^24,
// which HeadRenderer checks): lavapipe offers no multisampled integer targets. 0 = nothing.
// A cut-out card covers the samples its texture's alpha says (cutout.glsl); the target
// has one channel, the alpha only decides coverage.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
layout(std430, binding = 5) readonly buffer Triangles { uint triangles[]; };
#include "shading.glsl"
#include "cutout.glsl"

layout(location = 0) out vec4 out_triangle;

void main() {
  float alpha = coverage(uint(gl_PrimitiveID));
  if (alpha < 0.5 / float(frame.counts.w * 8u)) discard;  // no sample at any sample count
  out_triangle = vec4(float(gl_PrimitiveID + 1), 0.0, 0.0, alpha);
}
