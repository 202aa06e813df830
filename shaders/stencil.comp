#version 450
// Pass 3, OpenSubdiv: refined[r] = sum_j weight[j] * control[index[j]] over the
// stencil of refined vertex r (Far::StencilTable flattened to CSR on the CPU). The
// stencils' offsets and entries and the control points are read as texels (vk::TexelView
// says why).
layout(local_size_x = 256) in;
layout(std430, binding = 0) writeonly buffer Out { vec4 refined[]; };
layout(binding = 1) uniform usamplerBuffer offsets;
layout(binding = 2) uniform samplerBuffer control;
layout(binding = 3) uniform usamplerBuffer indices;
layout(binding = 4) uniform samplerBuffer weights;
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint r = gl_GlobalInvocationID.x;
  if (r >= params.vertex_count) return;
  vec4 p = vec4(0.0);  // w, the lip share, refines like the position
  const uint first = texelFetch(offsets, int(r)).r, end = texelFetch(offsets, int(r) + 1).r;
  for (uint j = first; j < end; ++j)
    p += texelFetch(weights, int(j)).r * texelFetch(control, int(texelFetch(indices, int(j)).r));
  refined[r] = p;
}
