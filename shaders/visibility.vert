#version 450
#extension GL_GOOGLE_include_directive : require
// Visibility pass (and the benchmark's raster floor): positions only. Everything else a
// pixel needs is fetched by the shading pass from the triangle the samples saw (and by the
// visibility pass's fragments of a cut-out card, cutout.glsl).
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Normals { vec4 nrm[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"

void main() { gl_Position = frame.view_proj * vec4(pos[gl_VertexIndex].xyz, 1.0); }
