#version 450
// Pass 4b, normals: each refined vertex sums the area-weighted normals of its incident
// triangles (triangle_setup.comp) in a fixed order (no float atomics, so the bits never change).
// The vertices' lists of triangles and the triangles' normals are read as texels
// (vk::TexelView says why).
layout(local_size_x = 256) in;
layout(std430, binding = 0) writeonly buffer Out { vec4 normal[]; };
layout(binding = 1) uniform usamplerBuffer offsets;
layout(binding = 2) uniform samplerBuffer face_normal;
layout(binding = 3) uniform usamplerBuffer faces;
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= params.vertex_count) return;
  vec3 n = vec3(0.0);
  const uint first = texelFetch(offsets, int(v)).r, end = texelFetch(offsets, int(v) + 1).r;
  for (uint i = first; i < end; ++i) n += texelFetch(face_normal, int(texelFetch(faces, int(i)).r)).xyz;
  float len = length(n);
  normal[v] = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
