#version 450
// Pass 4b, normals: each refined vertex sums the area-weighted normals of its incident
// triangles (triangle_setup.comp) in a fixed order (no float atomics, so the bits never change).
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer FaceNormals { vec4 face_normal[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) readonly buffer Faces { uint faces[]; };
layout(std430, binding = 3) writeonly buffer Out { vec4 normal[]; };
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= params.vertex_count) return;
  vec3 n = vec3(0.0);
  for (uint i = offsets[v]; i < offsets[v + 1]; ++i) n += face_normal[faces[i]].xyz;
  float len = length(n);
  normal[v] = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
