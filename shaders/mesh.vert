#version 450
#extension GL_GOOGLE_include_directive : require
// Main pass vertex stage: positions and normals come from the compute passes' buffers.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Normals { vec4 nrm[]; };
layout(std430, binding = 2) readonly buffer Uvs { vec2 uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec2 texcoord;
layout(location = 3) out float lip_share;

void main() {
  vec3 p = pos[gl_VertexIndex].xyz;
  world_position = p;
  world_normal = nrm[gl_VertexIndex].xyz;
  texcoord = uv[gl_VertexIndex];
  lip_share = pos[gl_VertexIndex].w;
  gl_Position = frame.view_proj * vec4(p, 1.0);
}
