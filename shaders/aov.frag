#version 450
#extension GL_GOOGLE_include_directive : require
// AOV pass, one sample per pixel: normal, albedo, depth and object id. Ids must not be
// averaged by an MSAA resolve (and lavapipe has no multisampled integer targets), and
// keeping the AOVs out of the MSAA pass leaves that pass one target to shade and resolve.
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec2 texcoord;
layout(location = 3) in float lip_share;

layout(location = 0) out vec4 out_normal;
layout(location = 1) out vec4 out_albedo;
layout(location = 2) out float out_depth;
layout(location = 3) out uint out_object;

void main() {
  uint object = triangle_object[gl_PrimitiveID];
  vec3 n = normalize(world_normal);
  vec3 v = normalize(frame.camera_position.xyz - world_position);
  if (dot(n, v) < 0.0) n = -n;
  out_normal = vec4(n, 0.0);
  out_albedo = vec4(surface_albedo(frame.materials[object], world_position, lip_share), 1.0);
  out_depth = -(frame.view * vec4(world_position, 1.0)).z;
  out_object = object + 1u;
}
