#version 450
// Pass 1, morph on the control cage: P = B + sum_t share[t] * delta[v][t], the sparse
// per-vertex list of difference-shape deltas (t = 2q: PCA'q+, t = 2q+1: PCA'q-).
// A gather per vertex in a fixed order: no atomics, the same bits every run.
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Base { vec4 base[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) readonly buffer Deltas { vec4 deltas[]; };  // xyz = delta, w = target index
layout(std430, binding = 3) readonly buffer Shares { float shares[]; };
layout(std430, binding = 4) writeonly buffer Out { vec4 morphed[]; };
layout(push_constant) uniform Params { uint vertex_count; } params;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= params.vertex_count) return;
  vec3 p = base[v].xyz;
  for (uint i = offsets[v]; i < offsets[v + 1]; ++i) {
    vec4 d = deltas[i];
    p += shares[uint(d.w)] * d.xyz;
  }
  morphed[v] = vec4(p, base[v].w);  // w: the lip share, carried along
}
