#version 450
#extension GL_GOOGLE_include_directive : require
// The visibility pass's draw of the cut-out cards (brows, lashes, hair): a sample keeps the
// card's triangle where the texture's alpha says it covers (cutout.glsl), in its own draw so
// the opaque triangles keep the plain fragment stage (visibility.frag) and its early depth test.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
layout(std430, binding = 5) readonly buffer Triangles { uint triangles[]; };
#include "shading.glsl"
#include "cutout.glsl"

layout(push_constant) uniform Draw { uint first_triangle; } draw;
layout(location = 0) out vec4 out_triangle;  // the target has one channel: alpha only decides coverage

void main() {
  uint t = draw.first_triangle + uint(gl_PrimitiveID);
  float alpha = coverage(t);
  if (alpha < 0.5 / float(frame.counts.w * 8u)) discard;  // no sample at any sample count
  out_triangle = vec4(float(t + 1u), 0.0, 0.0, alpha);
}
