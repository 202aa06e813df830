#version 450
#extension GL_GOOGLE_include_directive : require
// The benchmark's raster floor: positions only, over the head's own index buffer (the
// cheapest vertex stage for the same triangles; the visibility pass's also numbers them).
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
#include "shading.glsl"

void main() { gl_Position = frame.view_proj * vec4(pos[gl_VertexIndex].xyz, 1.0); }
