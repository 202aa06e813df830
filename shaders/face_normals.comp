#version 450
// Pass 4a, normals: each refined triangle's cross product, whose length is twice its area
// (area weighting for free). Computed once per triangle, not once per corner: normals.comp
// then sums these, so a vertex reads one vector per triangle instead of its three corners.
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Triangles { uint tri[]; };
layout(std430, binding = 2) writeonly buffer FaceNormals { vec4 face_normal[]; };
layout(push_constant) uniform Params { uint triangle_count; } params;

void main() {
  uint f = gl_GlobalInvocationID.x;
  if (f >= params.triangle_count) return;
  vec3 a = pos[tri[3 * f]].xyz, b = pos[tri[3 * f + 1]].xyz, c = pos[tri[3 * f + 2]].xyz;
  face_normal[f] = vec4(cross(b - a, c - a), 0.0);
}
