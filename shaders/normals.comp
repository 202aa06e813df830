#version 450
// Pass 4, normals: each refined vertex gathers the area-weighted normals of its
// incident triangles in a fixed order (no float atomics, so the bits never change).
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Triangles { uint tri[]; };
layout(std430, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 3) readonly buffer Faces { uint faces[]; };
layout(std430, binding = 4) writeonly buffer Out { vec4 normal[]; };
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= params.vertex_count) return;
  vec3 n = vec3(0.0);
  for (uint i = offsets[v]; i < offsets[v + 1]; ++i) {
    uint f = faces[i];
    vec3 a = pos[tri[3 * f]].xyz, b = pos[tri[3 * f + 1]].xyz, c = pos[tri[3 * f + 2]].xyz;
    n += cross(b - a, c - a);  // length = 2 * area: area weighting for free
  }
  float len = length(n);
  normal[v] = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
