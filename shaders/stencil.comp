#version 450
// Pass 3, OpenSubdiv: refined[r] = sum_j weight[j] * control[index[j]] over the
// stencil of refined vertex r (Far::StencilTable flattened to CSR on the CPU).
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Control { vec4 control[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) readonly buffer Indices { uint indices[]; };
layout(std430, binding = 3) readonly buffer Weights { float weights[]; };
layout(std430, binding = 4) writeonly buffer Out { vec4 refined[]; };
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint r = gl_GlobalInvocationID.x;
  if (r >= params.vertex_count) return;
  vec4 p = vec4(0.0);  // w, the lip share, refines like the position
  for (uint j = offsets[r]; j < offsets[r + 1]; ++j) p += weights[j] * control[indices[j]];
  refined[r] = p;
}
